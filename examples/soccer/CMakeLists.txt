# examples/soccer: 2-D SPL soccer simulator around tacit::TeamAgent — world physics and referee,
# scripted opponents, perception model, behaviour, lockstep match runner over shaped inproc
# channels, metrics, result files and SVG pictures. Deterministic from a seed; no threads inside
# one match (tacit-sim runs whole matches in parallel).
add_library(tacit_soccer STATIC
  src/sim_params.cpp
  src/sim_params_yaml.cpp
  src/world.cpp
  src/walk_controller.cpp
  src/behaviour.cpp
  src/opponents.cpp
  src/perception.cpp
  src/metrics.cpp
  src/svg.cpp
  src/snapshot_svg.cpp
  src/trace.cpp
  src/match.cpp
  src/team_runtime.cpp
  src/duel.cpp
  src/league.cpp
  src/team_agent_adapter.cpp
  src/report.cpp
  src/shot_outcomes.cpp
  src/parallel.cpp
  src/sweep.cpp)
add_library(tacit::soccer ALIAS tacit_soccer)
target_include_directories(tacit_soccer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(tacit_soccer
  PUBLIC tacit_core_world tacit_core_coordination tacit_core_codec tacit_core_agent tacit_netem
         tacit_transport tacit_packet_path nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE Boost::headers yaml-cpp tacit_warnings)
target_compile_features(tacit_soccer PUBLIC cxx_std_20)

add_executable(tacit-sim src/tacit_sim_main.cpp src/sim_cli.cpp)
target_link_libraries(tacit-sim PRIVATE tacit_soccer tacit_agent_params_yaml CLI11::CLI11
                                        spdlog::spdlog Threads::Threads tacit_warnings)
