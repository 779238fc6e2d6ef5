# services/process: tacit_process, tacit::ChildProcess — the one way tacit starts a program
# (team-up's daemons and simulator, tacit-exchange's peer, the multi-process tests, tacit-bench).
add_library(tacit_process STATIC src/child_process.cpp)
target_include_directories(tacit_process PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(tacit_process PRIVATE Threads::Threads tacit_warnings)
