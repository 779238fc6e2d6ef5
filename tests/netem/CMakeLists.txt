# netem shaper tests: inproc channels on one InprocBus with a ManualClock, each wrapped in a
# shaper. Statistical tests use fixed seeds and >= 100k samples.
tacit_add_test(test_shaper_profile SOURCES test_shaper_profile.cpp LIBS tacit_netem)
target_compile_definitions(test_shaper_profile PRIVATE
  TACIT_SHAPER_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/shaper")
tacit_add_test(test_shaper_rng SOURCES test_shaper_rng.cpp LIBS tacit_netem)
tacit_add_test(test_shaper_channel SOURCES test_shaper_channel.cpp LIBS tacit_netem)
target_compile_definitions(test_shaper_channel PRIVATE
  TACIT_SHAPER_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/shaper")
tacit_add_test(test_shaper_budget SOURCES test_shaper_budget.cpp LIBS tacit_netem)
tacit_add_test(test_shaper_loss SOURCES test_shaper_loss.cpp LIBS tacit_netem Eigen3::Eigen)
tacit_add_test(test_shaper_delay SOURCES test_shaper_delay.cpp LIBS tacit_netem)
# load_shaper_profile on directories, devices, FIFOs, oversized files (fuzzing finding).
tacit_add_test(test_shaper_profile_files SOURCES test_shaper_profile_files.cpp LIBS tacit_netem)
