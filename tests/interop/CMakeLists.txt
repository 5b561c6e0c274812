# A client written with Eclipse Cyclone DDS (Debian's cyclonedds-dev; idlc is in cyclonedds-tools)
# from idl/ alone, against the real planner and kinematics services (docs/dds.md, "The wire
# contract"). Built only when Cyclone DDS is installed (deploy/install-deps.sh installs it).
find_package(CycloneDDS QUIET)
find_program(DELTA_CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT DELTA_CYCLONE_IDLC)
  message(STATUS "Cyclone DDS not found: tests/interop is not built")
  return()
endif()

enable_language(C)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen})
set(cyclone_sources)
foreach(name Common Kinematics Plan)
  add_custom_command(
    OUTPUT ${gen}/${name}.c ${gen}/${name}.h
    COMMAND ${DELTA_CYCLONE_IDLC} -I ${PROJECT_SOURCE_DIR}/idl ${PROJECT_SOURCE_DIR}/idl/${name}.idl
    WORKING_DIRECTORY ${gen}
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${name}.idl ${PROJECT_SOURCE_DIR}/idl/Common.idl
    COMMENT "idlc (Cyclone DDS) ${name}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${gen}/${name}.c)
endforeach()

add_executable(cyclone_client cyclone_client.c ${cyclone_sources})
target_include_directories(cyclone_client PRIVATE ${gen})
target_link_libraries(cyclone_client PRIVATE CycloneDDS::ddsc m)
set_target_properties(cyclone_client PROPERTIES C_STANDARD 11)

add_test(NAME interop_cyclone_client
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(interop_cyclone_client PROPERTIES LABELS integration TIMEOUT 300)
