# delta-simrobot: the simulated robot process (drives side of delta/exec/setpoint and
# delta/exec/state); a real drive bridge can take its place.
add_library(delta_simrobot_node STATIC simrobot_node.cpp)
target_include_directories(delta_simrobot_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_simrobot_node PUBLIC delta::sim delta::dds delta::dds_convert
                                          PRIVATE delta::warnings)

add_executable(delta-simrobot main.cpp)
target_link_libraries(delta-simrobot PRIVATE delta_simrobot_node delta::warnings)
install(TARGETS delta-simrobot RUNTIME DESTINATION bin)
