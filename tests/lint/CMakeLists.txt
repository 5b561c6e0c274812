# Checks of the source tree itself (no build products needed).
add_test(NAME lint.fastdds_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_includes.cmake)

# The install rules against the systemd units (needs the built programs: DDS builds only).
if(DELTA_WITH_DDS)
  add_test(NAME lint.install_units
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_units_prefix
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_units.cmake)
endif()

# No function of common/, services/, client/ or examples/ longer than 120 lines (the longest are
# printed).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME lint.function_length
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/function_length.py --max 120
                   --top 5 ${PROJECT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/services
                   ${PROJECT_SOURCE_DIR}/client ${PROJECT_SOURCE_DIR}/examples)
  # The DDS-Security grants: topics.hpp, make-keystore.sh and docs/security.md agree.
  add_test(NAME lint.permission_table
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/permission_table.py
                   ${PROJECT_SOURCE_DIR})
endif()
