# delta::client: the client library of the running system (client.hpp: plan, execute, stop, IK,
# FK, verify, each with a timeout and a cancel token) on the request/reply layer of common/dds.
# Its header includes no DDS header; the IDL conversions stay in convert.cpp.
add_library(delta_client STATIC client.cpp convert.cpp)
add_library(delta::client ALIAS delta_client)
target_include_directories(delta_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(delta_client PUBLIC delta::planning delta::sim
                                   PRIVATE delta::dds delta::dds_convert delta::exec_convert
                                           delta::warnings)
