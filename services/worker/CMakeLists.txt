# delta-worker: the island worker over DDS (docs/design.md §4, docs/islands.md).
add_library(delta_worker_service STATIC worker_service.cpp)
target_include_directories(delta_worker_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_worker_service PUBLIC delta::dds_convert PRIVATE delta::warnings)

add_executable(delta-worker main.cpp)
target_link_libraries(delta-worker PRIVATE delta_worker_service delta::warnings)
install(TARGETS delta-worker RUNTIME DESTINATION bin)
