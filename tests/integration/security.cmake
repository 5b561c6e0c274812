# DDS-Security over the real processes (docs/security.md): keystores made once by the project's
# script (fixture), then the happy path and one test per intruder, each on its own DDS domain.
add_executable(delta-secure-probe ${CMAKE_CURRENT_LIST_DIR}/secure_probe.cpp)
target_link_libraries(delta-secure-probe PRIVATE delta::dds delta::warnings)

set(delta_security_dir ${PROJECT_BINARY_DIR}/tests/security-keystores)
set(delta_security_args ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} $<TARGET_FILE:delta-secure-probe>
                        ${delta_security_dir})
add_test(NAME security_keystores_setup
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/security_test.sh setup ${delta_security_args})
add_test(NAME security_keystores_cleanup
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/security_test.sh cleanup ${delta_security_args})
set_tests_properties(security_keystores_setup PROPERTIES FIXTURES_SETUP delta_keystores
                     LABELS integration TIMEOUT 180)
set_tests_properties(security_keystores_cleanup PROPERTIES FIXTURES_CLEANUP delta_keystores
                     LABELS integration TIMEOUT 60)
foreach(case keystore_script happy_path intruder_open other_ca not_permitted tampered_permissions expired_certificate)
  add_test(NAME security_${case}
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/security_test.sh ${case} ${delta_security_args})
  set_tests_properties(security_${case} PROPERTIES FIXTURES_REQUIRED delta_keystores
                       LABELS integration TIMEOUT 240)
endforeach()

# The options, the keystore's files and the properties (no DDS traffic).
add_executable(delta_security_options_tests ${CMAKE_CURRENT_LIST_DIR}/test_security_options.cpp)
target_link_libraries(delta_security_options_tests PRIVATE delta::dds GTest::gtest_main delta::warnings)
gtest_discover_tests(delta_security_options_tests PROPERTIES LABELS integration TIMEOUT 60
                     DISCOVERY_TIMEOUT 60)
