# libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined): configured only with
# -DDELTA_FUZZ=ON, in a build folder of their own (tests/fuzz/run.sh makes it). The whole project is
# then compiled with -fsanitize=fuzzer-no-link,address,undefined (see the top-level CMakeLists.txt).
set(delta_fuzz_link -fsanitize=fuzzer,address,undefined)

add_executable(fuzz_requests fuzz_requests.cpp)
target_link_libraries(fuzz_requests PRIVATE delta_planner_service delta_kinematics_service
                                            delta::exec_convert delta::dds_convert)
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE delta::planning)
add_executable(fuzz_plan_file fuzz_plan_file.cpp)
target_link_libraries(fuzz_plan_file PRIVATE delta::planning)
add_executable(fuzz_csv fuzz_csv.cpp)
target_link_libraries(fuzz_csv PRIVATE delta::planning)
foreach(t fuzz_requests fuzz_config fuzz_plan_file fuzz_csv)
  target_link_options(${t} PRIVATE ${delta_fuzz_link})
endforeach()

# The seed corpora (valid samples of every request type, configs, a plan folder).
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE delta_planner_service delta::exec_convert delta::client
                                         delta::dds_convert)
target_link_options(fuzz_seeds PRIVATE -fsanitize=address,undefined)
