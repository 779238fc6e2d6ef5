# services/: programs built on the core and the transport, one folder each:
#   cli      — the `tacit` command-line tool (`tacit solve ...`, docs/cli.md)
#   exchange — tacit-exchange: two processes over DDS through the shaper (deploy/dev.sh demo)
#   tacitd   — the per-robot daemon
# A listed folder is built once it has a CMakeLists.txt.
foreach(service cli exchange tacitd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
