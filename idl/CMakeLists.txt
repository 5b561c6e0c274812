# IDL contracts, generated with fastddsgen at build time into the build tree (never committed).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(DELTA_IDL_FILES Common Kinematics Plan Execution Island Belt)
set(DELTA_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${DELTA_IDL_GEN_DIR})

set(delta_idl_all_idl)
foreach(name IN LISTS DELTA_IDL_FILES)
  list(APPEND delta_idl_all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()

set(delta_idl_sources)
set(delta_idl_previous)
foreach(name IN LISTS DELTA_IDL_FILES)
  set(outputs ${DELTA_IDL_GEN_DIR}/${name}.h ${DELTA_IDL_GEN_DIR}/${name}.cxx
              ${DELTA_IDL_GEN_DIR}/${name}PubSubTypes.h ${DELTA_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
  # -cs: identifiers are case-sensitive (member `geometry` of type `Geometry`). The runs are
  # chained (each depends on the previous one's outputs): two fastddsgen runs at once (ninja -j2)
  # preprocess the included Common.idl into the same temporary file and can read each other's
  # half-written copy ("Common.idl:1:0: error: mismatched input '<EOF>'"), failing the build.
  # Each run writes into its own staging folder and only its own four files are copied to gen/,
  # when they changed: fastddsgen also rewrites the code of every IDL file it includes (each run
  # rewrote Common.h), which left the earlier runs' outputs older than their inputs, so every
  # build regenerated everything and recompiled all that includes the generated headers.
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/stage/${name})
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -cs -replace -d ${stage} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${stage}/${name}.h ${stage}/${name}.cxx
            ${stage}/${name}PubSubTypes.h ${stage}/${name}PubSubTypes.cxx ${DELTA_IDL_GEN_DIR}
    DEPENDS ${delta_idl_all_idl} ${delta_idl_previous}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND delta_idl_sources ${DELTA_IDL_GEN_DIR}/${name}.cxx ${DELTA_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
  set(delta_idl_previous ${DELTA_IDL_GEN_DIR}/${name}.h)
endforeach()

add_library(delta_idl STATIC ${delta_idl_sources})
add_library(delta::idl ALIAS delta_idl)
# SYSTEM: the generated headers are not ours to keep warning-free.
target_include_directories(delta_idl SYSTEM PUBLIC ${DELTA_IDL_GEN_DIR})
target_link_libraries(delta_idl PUBLIC fastrtps fastcdr)
set_target_properties(delta_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
