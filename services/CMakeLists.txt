# services/: programs built on the core and the transport. Each service lives in its own folder
# (cli = the `tacit` command-line tool; tacitd = the daemon, added by its own issue).
foreach(service cli tacitd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${service}/CMakeLists.txt)
    add_subdirectory(${service})
  endif()
endforeach()
