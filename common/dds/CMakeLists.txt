# DDS helpers (delta::dds): participant RAII, typed endpoints, request/reply, QoS profiles,
# shutdown signals. The only place under common/ that includes Fast DDS headers.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_library(delta_dds participant.cpp security.cpp status.cpp shutdown.cpp service_cli.cpp identity.cpp
            bounded.cpp bounds.cpp)
add_library(delta::dds ALIAS delta_dds)
target_include_directories(delta_dds PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_compile_definitions(delta_dds PRIVATE
  DELTA_QOS_DEFAULT_FILE="${PROJECT_SOURCE_DIR}/deploy/qos/delta_qos.xml")
target_link_libraries(delta_dds PUBLIC delta::idl fastrtps fastcdr Threads::Threads
                                PRIVATE delta::warnings)

# IDL <-> math conversions shared by the services and deltactl.
add_library(delta_dds_convert convert.cpp island_convert.cpp)
add_library(delta::dds_convert ALIAS delta_dds_convert)
target_link_libraries(delta_dds_convert PUBLIC delta::dds delta::planning PRIVATE delta::warnings)

# IDL <-> sim conversions of the execution messages (executor, simulated robot, deltactl, tests).
add_library(delta_exec_convert STATIC exec_convert.cpp)
add_library(delta::exec_convert ALIAS delta_exec_convert)
target_link_libraries(delta_exec_convert PUBLIC delta::sim delta::dds delta::dds_convert
                                         PRIVATE delta::warnings)

install(FILES ${PROJECT_SOURCE_DIR}/deploy/qos/delta_qos.xml DESTINATION share/delta/qos)
