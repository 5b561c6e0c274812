# benchmarks (printed figures, never tests)
if(DELTA_WITH_DDS)
  # Executor setpoint period jitter over DDS with the real processes.
  add_executable(bench_setpoint_jitter bench_setpoint_jitter.cpp)
  target_include_directories(bench_setpoint_jitter PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit
                                                           ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_setpoint_jitter PRIVATE delta::exec_convert delta::warnings)
  target_compile_definitions(bench_setpoint_jitter PRIVATE
    DELTA_EXECUTOR_EXE="$<TARGET_FILE:delta-executor>"
    DELTA_SIMROBOT_EXE="$<TARGET_FILE:delta-simrobot>")
  add_dependencies(bench_setpoint_jitter delta-executor delta-simrobot)
endif()

if(DELTA_WITH_DDS)
  # Kinematics round trip p50/p99 and plan over DDS vs in-process, with the real processes.
  add_executable(bench_dds bench_dds.cpp)
  target_include_directories(bench_dds PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_dds PRIVATE deltactl_remote delta_kinematics_service delta_planner_service
                                          delta::dds_convert delta::warnings)
  target_compile_definitions(bench_dds PRIVATE
    DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
    DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>")
  add_dependencies(bench_dds delta-planner delta-kinematics)
endif()

if(DELTA_WITH_DDS)
  # Cold start of a client: process start -> first reply, the example client spawned N times
  # against the real kinematics service and planner.
  add_executable(bench_cold_start bench_cold_start.cpp)
  target_include_directories(bench_cold_start PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_cold_start PRIVATE delta::warnings)
  target_compile_definitions(bench_cold_start PRIVATE
    DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
    DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>"
    DELTA_CLIENT_EXAMPLE_EXE="$<TARGET_FILE:delta-client-example>")
  add_dependencies(bench_cold_start delta-planner delta-kinematics delta-client-example)
endif()

if(DELTA_WITH_DDS)
  # Warm-started belt pick streams over DDS: latency p50/p99/max and the gap to a cold plan.
  add_executable(bench_pick_stream bench_pick_stream.cpp)
  target_include_directories(bench_pick_stream PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_pick_stream PRIVATE delta::client delta_belt_service delta::warnings)
  target_compile_definitions(bench_pick_stream PRIVATE
    DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>")
  add_dependencies(bench_pick_stream delta-planner)
endif()

# One objective evaluation of the paper's task on the search grid, and one dense verification.
find_package(benchmark REQUIRED)
add_executable(delta_bench_evaluate bench_evaluate.cpp)
target_link_libraries(delta_bench_evaluate PRIVATE delta::planning benchmark::benchmark delta::warnings)
target_compile_definitions(delta_bench_evaluate PRIVATE DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One whole plan of the paper's task at the paper's budget in one thread (optimization engineer).
add_executable(delta_bench_plan bench_plan.cpp)
target_link_libraries(delta_bench_plan PRIVATE delta::planning benchmark::benchmark delta::warnings)
target_compile_definitions(delta_bench_plan PRIVATE DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Island model (tests/bench/islands.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/islands.cmake)

if(DELTA_WITH_DDS)
  # DDS-Security cost: IK round trip and plan over DDS, security off / sign-only / encrypted.
  add_executable(bench_security bench_security.cpp)
  target_include_directories(bench_security PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_security PRIVATE delta::dds_convert delta::warnings)
  target_compile_definitions(bench_security PRIVATE
    DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DELTA_PLANNER_EXE="$<TARGET_FILE:delta-planner>"
    DELTA_KINEMATICS_EXE="$<TARGET_FILE:delta-kinematics>")
  add_dependencies(bench_security delta-planner delta-kinematics)
endif()
