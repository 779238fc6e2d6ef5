# libFuzzer targets (tests/fuzz/, docs/reliability.md "Fuzzing"). Included from the root
# CMakeLists.txt before any target is defined: with TACIT_BUILD_FUZZERS=ON every target of the
# project (our code and the generated IDL code) is compiled with coverage instrumentation and
# ASan+UBSan; the fuzz targets themselves link libFuzzer's main (-fsanitize=fuzzer).
# Only clang provides libFuzzer: another compiler is a configure error.
option(TACIT_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(TACIT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR
      "TACIT_BUILD_FUZZERS=ON needs clang (libFuzzer), but the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} (${CMAKE_CXX_COMPILER}). Configure a "
      "fresh build directory with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "
      "(or: cmake --preset fuzz).")
  endif()
  set(TACIT_FUZZ_SANITIZERS "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link,${TACIT_FUZZ_SANITIZERS}
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TACIT_FUZZ_SANITIZERS})
  # The targets themselves: tests/fuzz/CMakeLists.txt, added at the end of the root
  # CMakeLists.txt once every library exists.
endif()
