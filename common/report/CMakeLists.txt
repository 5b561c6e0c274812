# delta::report: reads what plans, studies and executions wrote; renders figures with gnuplot.
add_library(delta_report csv.cpp inputs.cpp gnuplot.cpp figures.cpp report.cpp)
add_library(delta::report ALIAS delta_report)
target_include_directories(delta_report PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(delta_report PUBLIC yaml-cpp delta::planning PRIVATE delta::warnings)
