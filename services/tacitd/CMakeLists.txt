# services/tacitd: the per-robot daemon. tacit_daemon holds everything testable (config loader,
# DaemonCore, logging, sd_notify, the run loop); tacitd is a thin main.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(tacit_daemon STATIC
  src/agent_config.cpp
  src/config.cpp
  src/daemon.cpp
  src/daemon_core.cpp
  src/daemon_stats.cpp
  src/game_controller_input.cpp
  src/deserialize_failure_log.cpp
  src/domain_ports.cpp
  src/io.cpp
  src/local_io.cpp
  src/logging.cpp
  src/memory_usage.cpp
  src/notify.cpp
  src/run.cpp
  src/shaped_link.cpp
  src/signal_fd.cpp)
target_include_directories(tacit_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tacit_daemon
  PUBLIC tacit_core_agent tacit_core_codec tacit_netem tacit_transport tacit_packet_path
  PRIVATE tacit_agent_params_yaml yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json
          PkgConfig::LIBSYSTEMD tacit_warnings)

add_executable(tacitd src/main.cpp)
target_link_libraries(tacitd PRIVATE tacit_daemon CLI11::CLI11 tacit_warnings)
