# bench/: tacit-bench (CLI11 subcommands; `transport` is bench/transport) and the small support
# library shared with the multi-process tests (ChildProcess).
add_library(tacit_child_process STATIC support/src/child_process.cpp)
target_include_directories(tacit_child_process PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/support/include>)
target_link_libraries(tacit_child_process PRIVATE tacit_warnings)
