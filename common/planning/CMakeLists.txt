add_library(delta_planning config.cpp fields.cpp json.cpp trajectory.cpp time_scaling.cpp problem.cpp
            task_suite.cpp pareto.cpp belt_pick.cpp belt_pick_history.cpp planner.cpp plan_io.cpp path_constraints.cpp pick.cpp admission.cpp
            strict_yaml.cpp safe_files.cpp deadline.cpp chunks.cpp)
add_library(delta::planning ALIAS delta_planning)
target_include_directories(delta_planning PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(delta_planning PUBLIC delta::math delta::optim yaml-cpp PRIVATE delta::warnings)
