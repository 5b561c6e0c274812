# The request's one range table from every route (YAML, deltactl's flags, the IDL) and the IDL
# round trip of random valid requests. Needs the DDS conversions and the planner's decoding.
if(DELTA_WITH_DDS)
  add_executable(test_request test_request_fields.cpp)
  target_include_directories(test_request PRIVATE ${PROJECT_SOURCE_DIR}/services/planner)
  target_link_libraries(test_request PRIVATE delta_planner_service delta::dds_convert
                                             GTest::gtest_main delta::warnings yaml-cpp)
  target_compile_definitions(test_request PRIVATE DELTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  DELTA_DELTACTL="$<TARGET_FILE:deltactl>")
  add_dependencies(test_request deltactl)
  gtest_discover_tests(test_request DISCOVERY_MODE PRE_TEST)
endif()
