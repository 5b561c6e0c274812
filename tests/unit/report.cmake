# report unit tests (need gnuplot at run time: Debian gnuplot-nox)
include(GoogleTest)
add_executable(test_report test_report.cpp test_report_plan.cpp)
target_link_libraries(test_report PRIVATE delta::report delta::planning delta::sim delta::study
                                          GTest::gtest_main
                                          delta::warnings)
gtest_discover_tests(test_report DISCOVERY_MODE PRE_TEST)

# deltactl pick-stream's book-keeping and report (services/deltactl/pick_stream.*).
add_executable(test_pick_stream test_pick_stream.cpp)
target_link_libraries(test_pick_stream PRIVATE deltactl_stream GTest::gtest_main delta::warnings)
gtest_discover_tests(test_pick_stream DISCOVERY_MODE PRE_TEST)

# deltactl report smoke tests (deltactl_check from planning.cmake: exit code and one JSON line).
if(COMMAND deltactl_check)
  set(_rpaper ${PROJECT_SOURCE_DIR}/deploy/config/paper.yaml)
  set(_rout ${CMAKE_CURRENT_BINARY_DIR}/report_smoke)
  file(MAKE_DIRECTORY ${_rout}/bad)
  file(WRITE ${_rout}/bad/trajectory.csv
       "t_s,x_m,y_m,z_m,q1_rad,q2_rad,q3_rad,dq1_rad_s,dq2_rad_s,dq3_rad_s,ddq1_rad_s2,ddq2_rad_s2,"
       "ddq3_rad_s2,dddq1_rad_s3,dddq2_rad_s3,dddq3_rad_s3\n0,oops,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"
       "0.001,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
  deltactl_check(report_plan_input 0 "\"status\":\"ok\".*\"feasible\":true"
                 plan --config ${_rpaper} --local --algorithm iboa --population 10 --iterations 4
                 --out ${_rout}/plan --force --json)
  deltactl_check(report_plan 0
                 "^\\{\"status\":\"ok\",\"report\":\"[^\"]*/report.md\",.*\"figures\":\\[\"[^\"]*/joints_angle.png\".*/path_yoz.png\",\"[^\"]*/convergence.png\"\\]\\}$"
                 report ${_rout}/plan --json)
  deltactl_check(report_no_gnuplot 1 "\"status\":\"gnuplot_error\".*gnuplot not found"
                 report ${_rout}/plan --out ${_rout}/never --gnuplot /nonexistent/gnuplot --json)
  set_tests_properties(deltactl.report_plan deltactl.report_no_gnuplot PROPERTIES
                       DEPENDS deltactl.report_plan_input)
  deltactl_check(report_malformed_csv 1
                 "\"status\":\"invalid_input\".*trajectory.csv:2, column 'x_m': 'oops' is not a finite"
                 report ${_rout}/bad --json)
  deltactl_check(report_missing_dir 1 "\"status\":\"invalid_input\".*/nonexistent.*not a directory"
                 report /nonexistent --json)
  deltactl_check(report_no_dir 2 "\"status\":\"invalid_argument\".*directory to report on is missing"
                 report --json)
  deltactl_check(report_plan_flag 0 "\"status\":\"ok\".*\"feasible\":true"
                 plan --config ${_rpaper} --local --algorithm iboa --population 8 --iterations 2
                 --out ${_rout}/flag --force --report --json)
  deltactl_check(report_plan_flag_needs_out 2 "\"status\":\"invalid_argument\".*--report needs --out"
                 plan --config ${_rpaper} --local --report --json)
  deltactl_check(report_bad_width 2 "\"status\":\"invalid_argument\".*--width.*'abc'"
                 report ${_rout}/plan --width abc --json)
endif()
