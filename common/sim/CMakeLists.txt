# delta::sim: simulated robot (servo + platform mode), executor logic, metrics, the robot config.
# No DDS.
add_library(delta_sim robot_model.cpp profiles.cpp execution.cpp robot_config.cpp motion_path.cpp
                      chain.cpp)
add_library(delta::sim ALIAS delta_sim)
target_include_directories(delta_sim PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(delta_sim PUBLIC delta::math delta::planning yaml-cpp PRIVATE delta::warnings)
target_compile_definitions(delta_sim PRIVATE
  DELTA_ROBOT_CONFIG_DEFAULT="${PROJECT_SOURCE_DIR}/deploy/config/robot.yaml")
