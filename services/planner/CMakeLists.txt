# delta-planner: the planning service over DDS.
add_library(delta_planner_service STATIC convert.cpp planner_service.cpp island_dispatch.cpp lanes.cpp)
target_include_directories(delta_planner_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_planner_service PUBLIC delta::dds_convert PRIVATE delta::warnings)

add_executable(delta-planner main.cpp)
target_link_libraries(delta-planner PRIVATE delta_planner_service delta::warnings)
install(TARGETS delta-planner RUNTIME DESTINATION bin)
