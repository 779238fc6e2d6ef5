# services/: programs built on the core and the transport, and the libraries they share, one
# folder each:
#   process  — tacit::ChildProcess (library: every program and test that starts a process)
#   packet_path — one robot's packet path (library: tacitd and the simulator use it)
#   agent_params — AgentParams from / to YAML (library: tacitd and the simulator use it)
#   cli      — the `tacit` command-line tool (`tacit solve ...`, docs/cli.md)
#   exchange — tacit-exchange: two processes over DDS through the shaper (deploy/dev.sh demo)
#   tacitd   — the per-robot daemon
# A listed folder is built once it has a CMakeLists.txt.
foreach(service process packet_path agent_params cli exchange tacitd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
