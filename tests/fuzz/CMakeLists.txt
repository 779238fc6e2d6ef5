# libFuzzer targets (TACIT_BUILD_FUZZERS=ON, clang; cmake/fuzz.cmake). One file per target, each
# linked with -fsanitize=fuzzer,address,undefined; the libraries they call are instrumented too.
# Seed corpora: corpus/<target>/, dictionaries: <target>.dict. How to run them and what they
# found: docs/reliability.md, "Fuzzing" (or: bash deploy/dev.sh fuzz [SECONDS]).
function(tacit_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS} tacit_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

tacit_add_fuzzer(fuzz_decode_event LIBS tacit_core_codec)
tacit_add_fuzzer(fuzz_daemon_config LIBS tacit_daemon tacit_netem)
target_compile_definitions(fuzz_daemon_config
  PRIVATE TACIT_FUZZ_SHAPER_DIR="${PROJECT_SOURCE_DIR}/deploy/shaper")
tacit_add_fuzzer(fuzz_shaper_profile LIBS tacit_netem)

add_custom_target(tacit_fuzzers DEPENDS fuzz_decode_event fuzz_daemon_config fuzz_shaper_profile)

# Regenerates corpus/fuzz_decode_event/ from real encode_event() payloads (not a fuzzer):
#   build-fuzz/fuzz/make_decode_corpus tests/fuzz/corpus/fuzz_decode_event
add_executable(make_decode_corpus make_decode_corpus.cpp)
set_target_properties(make_decode_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
target_link_libraries(make_decode_corpus PRIVATE tacit_core_codec tacit_warnings)
add_dependencies(tacit_fuzzers make_decode_corpus)
