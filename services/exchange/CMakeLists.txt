add_executable(tacit-exchange main.cpp)
target_link_libraries(tacit-exchange PRIVATE tacit_netem tacit_transport tacit_core_codec
  tacit_process CLI11::CLI11 nlohmann_json::nlohmann_json tacit_warnings)
