# delta-executor: streams checked plans as joint setpoints (docs/executor.md).
# The execution messages' IDL <-> sim conversions: common/dds/exec_convert.* (delta::exec_convert).

add_library(delta_executor_service STATIC executor_service.cpp)
target_include_directories(delta_executor_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_executor_service PUBLIC delta::exec_convert PRIVATE delta::warnings)

add_executable(delta-executor main.cpp)
target_link_libraries(delta-executor PRIVATE delta_executor_service delta::warnings)
install(TARGETS delta-executor RUNTIME DESTINATION bin)
