# Checks of the source tree itself (no build products needed).
add_test(NAME lint.fastdds_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_includes.cmake)
