# deltactl: the command-line client. Commands: commands.hpp (declarations), main.cpp (table).
# With DDS it also links its remote modes on the client library (client/client.hpp):
# deltactl_remote (a Session per command, remote_session.hpp; plan over the planner service and
# ik/fk/verify --remote, remote.hpp; execute over the executor, remote_execute.hpp); the
# integration tests and benchmarks link deltactl_remote too.
# The pick stream's book-keeping and report (no DDS): deltactl and its unit tests.
add_library(deltactl_stream STATIC pick_stream.cpp)
target_include_directories(deltactl_stream PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(deltactl_stream PUBLIC delta::planning delta::report PRIVATE delta::warnings)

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
  cmd_execute.cpp
  cmd_pick_stream.cpp)
# client/client.hpp (the remote outcomes' types) is plain C++: also without DDS.
target_include_directories(deltactl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(deltactl PRIVATE delta::planning delta::sim delta::study delta::report
                                       deltactl_stream delta::warnings)

if(DELTA_WITH_DDS)
  add_library(deltactl_remote STATIC remote_session.cpp remote_plan.cpp remote_kinematics.cpp
                                     remote_execute.cpp remote_pick_stream.cpp)
  target_include_directories(deltactl_remote PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(deltactl_remote PUBLIC delta::client delta::dds deltactl_stream
                                        PRIVATE delta::warnings)

  target_link_libraries(deltactl PRIVATE deltactl_remote)
  target_compile_definitions(deltactl PRIVATE DELTA_DELTACTL_REMOTE DELTA_DELTACTL_EXECUTE)
endif()

install(TARGETS deltactl RUNTIME DESTINATION bin)
