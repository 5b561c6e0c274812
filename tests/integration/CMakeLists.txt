# Integration tests: the real service processes over DDS on loopback, each test on its own domain.
add_executable(delta_integration_tests test_plan_service.cpp test_kinematics_service.cpp
                                       test_deltactl_remote.cpp test_malformed_payloads.cpp
                                       test_request_reply.cpp test_objective_modes.cpp
                                       test_planner_lanes.cpp test_time_limit.cpp
                                       test_bounds_service.cpp test_client.cpp test_belt.cpp
                                       test_belt_pick_service.cpp)
target_include_directories(delta_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(delta_integration_tests PRIVATE delta::dds_convert deltactl_remote
                      delta_planner_service delta_belt_service GTest::gtest_main delta::warnings)
target_compile_definitions(delta_integration_tests PRIVATE
  DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
  DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>"
  DELTA_CLIENT_EXAMPLE_EXE="$<TARGET_FILE:delta-client-example>"
  DELTA_BELT_EXE="$<TARGET_FILE:delta-belt>"
  DELTA_EXECUTOR_EXE="$<TARGET_FILE:delta-executor>")
add_dependencies(delta_integration_tests delta-planner delta-kinematics delta-client-example
                 delta-belt delta-executor)
include(GoogleTest)
# Each test in its own process (own DDS domain); they start processes, so give them time.
gtest_discover_tests(delta_integration_tests PROPERTIES LABELS integration TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)

# Executor + simulated robot (services/executor, services/simrobot).
add_executable(delta_executor_integration_tests test_executor_service.cpp test_robot_safety.cpp
                                                test_client_execute.cpp test_executor_chain.cpp)
target_include_directories(delta_executor_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(delta_executor_integration_tests PRIVATE delta::exec_convert delta::client
                                                       GTest::gtest_main delta::warnings)
target_compile_definitions(delta_executor_integration_tests PRIVATE
  DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
  DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>"
  DELTA_EXECUTOR_EXE="$<TARGET_FILE:delta-executor>"
  DELTA_SIMROBOT_EXE="$<TARGET_FILE:delta-simrobot>")
add_dependencies(delta_executor_integration_tests delta-executor delta-simrobot)
gtest_discover_tests(delta_executor_integration_tests PROPERTIES LABELS integration TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)

# deploy/run-local.sh start|status|stop with the real binaries.
add_test(NAME run_local_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_local_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(run_local_script PROPERTIES LABELS integration TIMEOUT 120)

# Island model: workers, faults, several hosts (tests/integration/islands.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/islands.cmake)

# End to end with the CLI: plan over DDS -> verify --remote -> execute on the simulated robot.
add_test(NAME end_to_end_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(end_to_end_cli PROPERTIES LABELS integration TIMEOUT 300)

# deltactl pick-stream with the real planner, executor, simulated robot and its own belt.
add_test(NAME pick_stream_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pick_stream_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(pick_stream_cli PROPERTIES LABELS integration TIMEOUT 300)

# DDS-Security: the happy path and five intruders over the real processes (security.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/security.cmake)

# Client churn (500 short-lived deltactl clients in bursts of 8) and deltactl against services
# killed or interrupted mid-call (tests/integration/churn_test.sh, cli_presence_test.sh).
add_test(NAME client_churn
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/churn_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(client_churn PROPERTIES LABELS integration TIMEOUT 900)
add_test(NAME cli_presence
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_presence_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(cli_presence PROPERTIES LABELS integration TIMEOUT 300)

# SIGTERM stops every service within its bound, mid-work (tests/integration/test_shutdown.cpp).
add_executable(delta_shutdown_tests test_shutdown.cpp)
target_include_directories(delta_shutdown_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(delta_shutdown_tests PRIVATE delta::exec_convert delta::dds_convert
                      GTest::gtest_main delta::warnings)
target_compile_definitions(delta_shutdown_tests PRIVATE
  DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
  DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>"
  DELTA_WORKER_EXE="$<TARGET_FILE:delta-worker>"
  DELTA_EXECUTOR_EXE="$<TARGET_FILE:delta-executor>"
  DELTA_SIMROBOT_EXE="$<TARGET_FILE:delta-simrobot>")
add_dependencies(delta_shutdown_tests delta-planner delta-kinematics delta-worker delta-executor
                 delta-simrobot)
gtest_discover_tests(delta_shutdown_tests PROPERTIES LABELS integration TIMEOUT 120
                     DISCOVERY_TIMEOUT 60)

# A link cut between network namespaces (services | deltactl) mid-plan and mid-execution: the
# call completes or fails clearly, the services rediscover, nothing runs twice (root only).
add_test(NAME link_cut
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_cut_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(link_cut PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)  # real liveliness leases: alone, as on a quiet cell

# The IDL's bounds without DDS traffic: bounded strings, sequence bounds, maximum sizes.
add_executable(delta_bounds_tests test_bounds.cpp)
target_link_libraries(delta_bounds_tests PRIVATE delta::exec_convert GTest::gtest_main delta::warnings)
gtest_discover_tests(delta_bounds_tests PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 60)
