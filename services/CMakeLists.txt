# services/: programs built on the core and the transport, one folder each:
#   cli    — the `tacit` command-line tool (`tacit solve ...`, docs/cli.md)
#   tacitd — the daemon (added by its own issue)
# A listed folder is built once it has a CMakeLists.txt.
# TODO(lead): add `exchange` (tacit-exchange, used by deploy/dev.sh demo) to the list once
# services/exchange/main.cpp compiles; it lacks #include "tacit/transport/inproc.hpp" (InprocBus
# is only forward-declared by transport.hpp).
foreach(service cli tacitd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
