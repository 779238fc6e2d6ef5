# netem/: the shaper, a Channel decorator that turns any transport into the paper's constrained
# radio (team budget, size limit, loss models, delay/jitter, rate, duplicate, corrupt, partitions,
# phases). Linux netem is not available in the target kernel: this is the only channel emulation.
add_library(tacit_netem
  src/stream_seed.cpp
  src/profile.cpp
  src/profile_yaml.cpp
  src/loss_model.cpp
  src/delay_model.cpp
  src/budget_ledger.cpp
  src/counters.cpp
  src/shaped_channel.cpp)
add_library(tacit::netem ALIAS tacit_netem)
target_include_directories(tacit_netem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tacit_netem
  PUBLIC tacit_transport tacit_core_common
  PRIVATE yaml-cpp Boost::boost tacit_warnings)
