# netem shaper tests: inproc channels on one InprocBus with a ManualClock, each wrapped in a
# shaper. Statistical tests use fixed seeds and >= 100k samples.
tacit_add_test(test_shaper_profile SOURCES test_shaper_profile.cpp LIBS tacit_netem)
target_compile_definitions(test_shaper_profile PRIVATE
  TACIT_SHAPER_PROFILE_DIR="${PROJECT_SOURCE_DIR}/deploy/shaper")
