add_library(delta_planning config.cpp fields.cpp json.cpp trajectory.cpp time_scaling.cpp problem.cpp
            task_suite.cpp pareto.cpp belt_pick.cpp belt_pick_history.cpp planner.cpp minimax_refine.cpp plan_io.cpp path_constraints.cpp pick.cpp admission.cpp
            strict_yaml.cpp safe_files.cpp deadline.cpp chunks.cpp)
add_library(delta::planning ALIAS delta_planning)
target_include_directories(delta_planning PUBLIC ${PROJECT_SOURCE_DIR}/common)
# NLopt's SLSQP: the minimax refinement (minimax_refine.cpp); only its C API, linked privately.
find_library(DELTA_NLOPT_LIBRARY nlopt REQUIRED)
find_path(DELTA_NLOPT_INCLUDE nlopt.h REQUIRED)
target_include_directories(delta_planning PRIVATE ${DELTA_NLOPT_INCLUDE})
target_link_libraries(delta_planning PUBLIC delta::math delta::optim yaml-cpp
                      PRIVATE ${DELTA_NLOPT_LIBRARY} delta::warnings)
