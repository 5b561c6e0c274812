# Small programs that use the project's libraries the way another program would.
# client/: delta::client against a running system (IK, a plan, a cancel, its cold-start time).
add_executable(delta-client-example client/main.cpp)
target_link_libraries(delta-client-example PRIVATE delta::client delta::warnings)
