# core/agent: TeamAgent, one robot's whole pipeline (Ψ, δ, f, V, UEM/W, Φ, events, budget).
add_library(tacit_core_agent
  src/coordination_mode.cpp
  src/team_agent.cpp
  src/team_table.cpp)
add_library(tacit::core_agent ALIAS tacit_core_agent)
target_include_directories(tacit_core_agent PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tacit_core_agent
  PUBLIC tacit_core_world tacit_core_geometry tacit_core_coordination
  PRIVATE tacit_warnings)
