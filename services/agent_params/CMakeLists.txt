# services/agent_params: AgentParams (the TeamAgent's coordination parameters) from / to YAML.
# tacit-sim (--agent-params) and tacitd (config key agent_params) both read it.
add_library(tacit_agent_params_yaml STATIC src/agent_params_yaml.cpp)
target_include_directories(tacit_agent_params_yaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tacit_agent_params_yaml
  PUBLIC tacit_core_agent
  PRIVATE yaml-cpp tacit_warnings)
target_compile_features(tacit_agent_params_yaml PUBLIC cxx_std_20)
