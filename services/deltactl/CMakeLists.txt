# deltactl: the command-line client. Commands: commands.hpp (declarations), main.cpp (table).
add_executable(deltactl
  main.cpp
  cli.cpp
  cmd_ik.cpp
  cmd_fk.cpp
  cmd_plan.cpp
  cmd_verify.cpp
  cmd_study.cpp
  study_suite.cpp
  cmd_report.cpp)
target_include_directories(deltactl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(deltactl PRIVATE delta::planning delta::study delta::report delta::warnings)
# deltactl execute (cmd_execute.cpp); its DDS client only with DDS (execute.cmake).
target_sources(deltactl PRIVATE cmd_execute.cpp)
if(DELTA_WITH_DDS)
  include(execute.cmake)
  target_link_libraries(deltactl PRIVATE deltactl_execute)
  target_compile_definitions(deltactl PRIVATE DELTA_DELTACTL_EXECUTE)
endif()
# deltactl's remote modes (plan over DDS by default, ik/fk/verify --remote): remote.cmake.
if(DELTA_WITH_DDS)
  target_link_libraries(deltactl PRIVATE deltactl_remote)
  target_compile_definitions(deltactl PRIVATE DELTA_DELTACTL_REMOTE)
endif()
