# examples/live: tacit-sim-live, the soccer simulator in real time as its own process for a team
# of tacitd daemons over the local DDS topics (docs/topics.md). `tacit team-up` starts it.
add_executable(tacit-sim-live src/live_main.cpp src/remote_agent.cpp
                              src/game_controller_standin.cpp)
target_link_libraries(tacit-sim-live PRIVATE tacit_soccer tacit_transport tacit_core_codec CLI11::CLI11
                                             nlohmann_json::nlohmann_json tacit_warnings)
# A perception flood (some of it malformed) to soak a tacitd: bench/memory_soak.sh.
add_executable(tacit-perception-flood src/perception_flood.cpp)
target_link_libraries(tacit-perception-flood PRIVATE tacit_transport CLI11::CLI11 tacit_warnings)
