# delta-belt: the simulated belt and vision process (publishes delta/belt/objects).
add_library(delta_belt_service STATIC belt_model.cpp belt_service.cpp)
target_include_directories(delta_belt_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_belt_service PUBLIC delta::math delta::planning delta::dds
                                                delta::dds_convert PRIVATE delta::warnings)

add_executable(delta-belt main.cpp)
target_link_libraries(delta-belt PRIVATE delta_belt_service delta::warnings)
install(TARGETS delta-belt RUNTIME DESTINATION bin)
