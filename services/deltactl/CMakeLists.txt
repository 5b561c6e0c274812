# deltactl: the command-line client. Commands: commands.hpp (declarations), main.cpp (table).
# With DDS it also links its remote modes: deltactl_remote (plan over the planner service,
# ik/fk/verify --remote: remote.hpp) and deltactl_execute (execute over the executor:
# remote_execute.hpp); the integration tests and benchmarks link deltactl_remote too.
add_executable(deltactl
  main.cpp
  cli.cpp
  cmd_ik.cpp
  cmd_fk.cpp
  cmd_plan.cpp
  cmd_verify.cpp
  cmd_study.cpp
  study_suite.cpp
  cmd_report.cpp
  cmd_execute.cpp)
target_include_directories(deltactl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(deltactl PRIVATE delta::planning delta::study delta::report delta::warnings)

if(DELTA_WITH_DDS)
  add_library(deltactl_remote STATIC remote_convert.cpp remote_plan.cpp remote_kinematics.cpp)
  target_include_directories(deltactl_remote PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(deltactl_remote PUBLIC delta::planning
                                        PRIVATE delta::dds_convert delta::warnings)

  add_library(deltactl_execute STATIC remote_execute.cpp)
  target_include_directories(deltactl_execute PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(deltactl_execute PUBLIC delta::sim
                                         PRIVATE delta::exec_convert delta::dds_convert
                                                 delta::warnings)

  target_link_libraries(deltactl PRIVATE deltactl_remote deltactl_execute)
  target_compile_definitions(deltactl PRIVATE DELTA_DELTACTL_REMOTE DELTA_DELTACTL_EXECUTE)
endif()

install(TARGETS deltactl RUNTIME DESTINATION bin)
