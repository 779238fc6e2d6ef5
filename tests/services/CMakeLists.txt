# tacit::ChildProcess (services/process) with /bin/sh as the child.
tacit_add_test(test_child_process SOURCES test_child_process.cpp LIBS tacit_process)
# Tests of the `tacit` command-line tool: test_cli_* run the built binary as a child process
# (run_tacit.hpp).
tacit_add_test(test_cli_solve SOURCES test_cli_solve.cpp
               LIBS tacit_process nlohmann_json::nlohmann_json)
tacit_add_test(test_cli_errors SOURCES test_cli_errors.cpp
               LIBS tacit_process nlohmann_json::nlohmann_json)
foreach(t test_cli_solve test_cli_errors)
  target_compile_definitions(${t} PRIVATE TACIT_BIN="$<TARGET_FILE:tacit>")
  add_dependencies(${t} tacit)
endforeach()
# tacit team-up: real tacitd processes and tacit-sim-live over DDS (both vendors, mixed, faults).
if(TARGET tacitd AND TARGET tacit-sim-live AND TACIT_WITH_CYCLONEDDS AND TACIT_WITH_FASTDDS)
  tacit_add_test(test_team_up SOURCES test_team_up.cpp
                 LIBS tacit_process nlohmann_json::nlohmann_json tacit_core_agent LABELS team)
  target_compile_definitions(test_team_up PRIVATE TACIT_BIN="$<TARGET_FILE:tacit>")
  add_dependencies(test_team_up tacit tacitd tacit-sim-live)
endif()
# In-process: one robot's packet path (services/packet_path) on an inproc bus.
tacit_add_test(test_packet_path SOURCES test_packet_path.cpp LIBS tacit_packet_path)
# In-process: the repair of a lost event by relays, end to end (TeamAgents, packet paths, shaper).
tacit_add_test(test_repair SOURCES test_repair.cpp LIBS tacit_packet_path tacit_netem)
# In-process: AgentParams from / to YAML (services/agent_params).
tacit_add_test(test_agent_params_yaml SOURCES test_agent_params_yaml.cpp
               LIBS tacit_agent_params_yaml)
target_compile_definitions(test_agent_params_yaml
  PRIVATE TACIT_EXAMPLE_PARAMS_DIR="${PROJECT_SOURCE_DIR}/examples/soccer/params")
# In-process: the JSON form of a TeamEvent.
tacit_add_test(test_cli_event_json SOURCES test_cli_event_json.cpp
               LIBS tacit_cli_solve tacit_core_codec)
# tacitd (services/tacitd): config loader and DaemonCore in-process; the binary as child processes.
if(TARGET tacit_daemon)
  tacit_add_test(test_tacitd_config SOURCES test_tacitd_config.cpp LIBS tacit_daemon)
  target_compile_definitions(test_tacitd_config PRIVATE TACIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET tacit_daemon)
  tacit_add_test(test_tacitd_core SOURCES test_tacitd_core.cpp LIBS tacit_daemon)
  tacit_add_test(test_tacitd_local SOURCES test_tacitd_local.cpp LIBS tacit_daemon)
  tacit_add_test(test_tacitd_memory SOURCES test_tacitd_memory.cpp LIBS tacit_daemon)
endif()
# tacitd as child processes talking over Cyclone DDS, Fast DDS and both: only where both vendors
# are built (a build without them has no DDS transport to start the daemons on).
if(TARGET tacit_daemon AND TACIT_WITH_CYCLONEDDS AND TACIT_WITH_FASTDDS)
  tacit_add_test(test_tacitd_process SOURCES test_tacitd_process.cpp
                 LIBS tacit_process nlohmann_json::nlohmann_json)
  target_compile_definitions(test_tacitd_process PRIVATE TACIT_TACITD="$<TARGET_FILE:tacitd>")
  add_dependencies(test_tacitd_process tacitd)
  # Separate hosts: network namespaces made by the test (root; says why and skips otherwise).
  tacit_add_test(test_tacitd_netns SOURCES test_tacitd_netns.cpp
                 LIBS tacit_process nlohmann_json::nlohmann_json LABELS multiprocess)
  target_compile_definitions(test_tacitd_netns PRIVATE TACIT_TACITD="$<TARGET_FILE:tacitd>")
  add_dependencies(test_tacitd_netns tacitd)
endif()
if(TARGET tacit_daemon)
  tacit_add_test(test_tacitd_install SOURCES test_tacitd_install.cpp)
  target_compile_definitions(test_tacitd_install PRIVATE TACIT_CMAKE_COMMAND="${CMAKE_COMMAND}"
                             TACIT_BUILD_DIR="${CMAKE_BINARY_DIR}"
                             TACIT_CONSUMER_CXX_FLAGS="${CMAKE_CXX_FLAGS}"
                             TACIT_CONSUMER_LINKER_FLAGS="${CMAKE_EXE_LINKER_FLAGS}")
  # It installs what these build: the core libraries and every program.
  add_dependencies(test_tacitd_install tacit_core_agent tacit_core_codec)
  foreach(program tacitd tacit tacit-exchange tacit-sim tacit-sim-live tacit-bench)
    if(TARGET ${program})
      add_dependencies(test_tacitd_install ${program})
    endif()
  endforeach()
endif()
# tacitd's GameController link on loopback (kernel-chosen ports) and DaemonCore under it.
if(TARGET tacit_daemon)
  tacit_add_test(test_tacitd_gc SOURCES test_tacitd_gc.cpp LIBS tacit_daemon)
endif()
