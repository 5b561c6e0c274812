# sim unit tests (simulated robot, profiles, executor logic)
include(GoogleTest)
add_executable(test_sim test_robot_model.cpp test_profiles.cpp test_execution.cpp
                        test_executor_property.cpp test_chain.cpp)
target_link_libraries(test_sim PRIVATE delta::sim GTest::gtest_main delta::warnings)
target_include_directories(test_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_sim PRIVATE DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sim DISCOVERY_MODE PRE_TEST)
