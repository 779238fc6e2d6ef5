# The `tacit` command-line tool (docs/cli.md). `tacit solve <cmd>` reads one JSON document and
# writes one: a thin JSON front end over the core algorithms. The commands are a library so that
# tests (and later tools) can call them in-process; main.cpp only does arguments, I/O and exit
# codes.
add_library(tacit_cli_solve STATIC
  src/json_input.cpp
  src/event_json.cpp
  src/solve.cpp
  src/solve_assign.cpp
  src/solve_dbscan.cpp
  src/solve_voronoi.cpp
  src/solve_elvd.cpp
  src/solve_codec.cpp)
target_include_directories(tacit_cli_solve PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(tacit_cli_solve
  PUBLIC tacit_core_common nlohmann_json::nlohmann_json
  PRIVATE tacit_core_codec tacit_core_coordination tacit_core_world tacit_core_geometry
          tacit_warnings)

# `tacit status` and `tacit team-up`: the team over the local DDS topics, and a whole team of
# tacitd processes with the live simulator (examples/live) on one host.
add_library(tacit_cli_team STATIC src/status.cpp src/team_up.cpp)
target_include_directories(tacit_cli_team PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(tacit_cli_team
  PUBLIC tacit_transport nlohmann_json::nlohmann_json
  PRIVATE tacit_core_agent tacit_agent_params_yaml tacit_process yaml-cpp tacit_warnings)
target_compile_definitions(tacit_cli_team PRIVATE TACIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(tacit src/main.cpp)
target_link_libraries(tacit PRIVATE tacit_cli_solve tacit_cli_team CLI11::CLI11 tacit_warnings)
