# planning unit tests (config, trajectory checks, problem, planner, plan files) and deltactl smoke
include(GoogleTest)
add_executable(test_planning
  test_config.cpp
  test_planning_trajectory.cpp
  test_chunks.cpp
  test_planning_problem.cpp
  test_planning_planner.cpp
  test_planning_io.cpp
  test_pick.cpp
  test_belt_pick.cpp
  test_time_scaling.cpp
  test_minimax_refine.cpp
  test_admission.cpp
  test_config_fuzz.cpp
  test_deadline.cpp
  test_failed_write.cpp
  test_output_folder.cpp
  alloc_counter.cpp)
target_link_libraries(test_planning PRIVATE delta::planning GTest::gtest_main delta::warnings yaml-cpp)
target_compile_definitions(test_planning PRIVATE DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_planning DISCOVERY_MODE PRE_TEST)

# deltactl smoke tests: run the built client with --json and check the status and exit code.
function(deltactl_check name expect_exit expect_regex)
  add_test(NAME deltactl.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:deltactl> -DEXPECT_EXIT=${expect_exit}
                   "-DEXPECT=${expect_regex}" "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli_check.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
set(_paper ${PROJECT_SOURCE_DIR}/deploy/config/paper.yaml)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/deltactl_smoke)
deltactl_check(ik_ok 0 "^\\{\"status\":\"ok\",\"joints_deg\":\\[[-0-9.e,]+\\]\\}$"
               ik --config ${_paper} --point -0.02 0.3 -1.25 --json)
deltactl_check(fk_ok 0 "^\\{\"status\":\"ok\",\"point_m\":\\[[-0-9.e,]+\\]\\}$"
               fk --joints 40 40 40 --json)
deltactl_check(ik_unreachable 1 "\"status\":\"unreachable\",\"message\":\"[^\"]*arm"
               ik --point 0 0 -3 --json)
deltactl_check(ik_missing_value 2 "\"status\":\"invalid_argument\".*--point"
               ik --point 0 0 --json)
deltactl_check(unknown_flag 2 "\"status\":\"invalid_argument\".*--pont" ik --pont 1 2 3 --json)
deltactl_check(unknown_command 2 "\"status\":\"invalid_argument\".*frobnicate" frobnicate --json)
deltactl_check(config_missing 2 "^\\{\"status\":\"config_error\",\"message\":\"file: got '/nonexistent.yaml'"
               plan --config /nonexistent.yaml --local --json)
deltactl_check(plan_bad_population 2 "\"status\":\"invalid_argument\".*--population"
               plan --config ${_paper} --local --population 1 --json)
deltactl_check(plan_baseline 0 "\"status\":\"ok\".*\"feasible\":true.*\"baseline\":\\{\"duration_s\""
               plan --config ${_paper} --local --algorithm none --out ${_out}/none --force --json)
# The baseline alone has an empty convergence log: its report has no convergence figure.
deltactl_check(report_baseline 0 "\"status\":\"ok\".*\"figures\":\\[.*path_yoz.png\"\\]"
               report ${_out}/none --out ${_out}/none-report --force --json)
set_tests_properties(deltactl.report_baseline PROPERTIES DEPENDS deltactl.plan_baseline)
deltactl_check(plan_iboa 0 "\"status\":\"ok\".*\"algorithm\":\"iboa\".*\"feasible\":true"
               plan --config ${_paper} --local --algorithm iboa --population 12 --iterations 6
               --out ${_out}/iboa --force --json)
deltactl_check(verify_plan 0 "\"status\":\"ok\".*\"source\":\"plan\""
               verify --trajectory ${_out}/iboa --json)
deltactl_check(verify_csv 0 "\"status\":\"ok\".*\"source\":\"csv\""
               verify --config ${_paper} --trajectory ${_out}/iboa/trajectory.csv --json)
set_tests_properties(deltactl.verify_plan deltactl.verify_csv PROPERTIES DEPENDS deltactl.plan_iboa)

# Pick requests: the standard cycle's cycle time and picks/min, and errors naming the flag/field.
deltactl_check(plan_standard_cycle 0 "\"status\":\"ok\".*\"feasible\":true.*\"cycle_time_s\":[0-9.e]+,\"picks_per_min\":[0-9.e]+,\"path_constraints\""
               plan --task standard-cycle --local --population 10 --iterations 5 --json)
deltactl_check(plan_pick_unreachable 2 "\"status\":\"invalid_argument\".*--pick \\(pick.pick_m\\).*pick unreachable"
               plan --local --pick 0 0 -3 --place 0 -0.1 -1.25 --lift 0.02 --json)
deltactl_check(plan_clearance_above 2 "\"status\":\"invalid_argument\".*--clearance \\(pick.clearance_m\\).*above the workspace"
               plan --local --pick 0 0.1 -1.25 --place 0 -0.1 -1.25 --lift 0.02 --clearance 0.95 --json)
deltactl_check(plan_unknown_task 2 "\"status\":\"config_error\".*task: got 'nope'"
               plan --local --task nope --json)
# deltactl as a careless user drives it: exit codes, messages, bounded work, safe output folders.
add_test(NAME deltactl.safety
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deltactl_safety_test.sh $<TARGET_FILE:deltactl> ${_paper})
set_tests_properties(deltactl.safety PROPERTIES TIMEOUT 300)
