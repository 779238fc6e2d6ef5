# services/packet_path: one robot's packet path between its TeamAgent and its team Channel (team
# and sequence filters, decode, stamp window, relays' checks, hellos, discovery hold, encode,
# publish). tacitd's DaemonCore and the simulator's match runner both use it.
add_library(tacit_packet_path STATIC src/packet_path.cpp)
target_include_directories(tacit_packet_path PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tacit_packet_path
  PUBLIC tacit_core_agent tacit_core_codec tacit_netem tacit_transport
  PRIVATE spdlog::spdlog tacit_warnings)
