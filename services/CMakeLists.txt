# services/: programs built on the core and the transport, one folder each:
#   packet_path — one robot's packet path (library: tacitd and the simulator use it)
#   cli      — the `tacit` command-line tool (`tacit solve ...`, docs/cli.md)
#   exchange — tacit-exchange: two processes over DDS through the shaper (deploy/dev.sh demo)
#   tacitd   — the per-robot daemon
# A listed folder is built once it has a CMakeLists.txt.
foreach(service packet_path cli exchange tacitd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
