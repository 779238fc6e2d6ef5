# One Catch2 executable per test file; every TEST_CASE becomes its own CTest entry.

# Extra compile options for everything built under tests/ (test sources, Catch's main, the peer
# processes), after the build type's own: deploy/dev.sh and the asan preset set -Og. The
# libraries and tools under test keep the tree's optimisation level. (A test TU at -Og compiles
# in about 0.6x the time of -O1 under ASan+UBSan and 0.5-0.8x of -O2; docs/reliability.md,
# "CI time".)
set(TACIT_TEST_COMPILE_OPTIONS "" CACHE STRING
    "Extra compile options for the sources under tests/ (e.g. -Og)")
add_compile_options(${TACIT_TEST_COMPILE_OPTIONS})

add_library(tacit_catch_main STATIC catch_main.cpp)
target_link_libraries(tacit_catch_main PUBLIC Catch2::Catch2)

# tacit_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
function(tacit_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE tacit_catch_main ${T_LIBS} tacit_warnings)
  # "-w NoTests": a CTest entry whose name matches no test case fails instead of passing empty.
  # (Test case names must not contain ',' ';' '[' or start with '-': Catch's test-spec syntax.)
  # Label `team`: a multiprocess test of a whole team (tacit team-up); left out of the ASan suite
  # (deploy/dev.sh sanitizer_suite). One label per test: catch_discover_tests passes it on as
  # one property value.
  if("multiprocess" IN_LIST T_LABELS OR "team" IN_LIST T_LABELS)
    # Whole teams of real-time processes (tacitd, the live simulator) run alone, so that their
    # timing bounds (rejoin within 3 s, daemons stopping within 2 s) do not depend on what else
    # runs. (Low agreement in the kill -9 case is not a symptom of load: docs/reliability.md,
    # "Faults".)
    catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
      PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL TRUE)
  elseif(T_LABELS)
    catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
      PROPERTIES LABELS "${T_LABELS}")
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests)
  endif()
endfunction()

set(TACIT_TEST_AREAS "transport;netem;core_geometry;core_world;core_coordination;core_codec;core_agent;services;soccer;bench"
  CACHE STRING "Test folders to build (a subset speeds up work on one area)")
foreach(area ${TACIT_TEST_AREAS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Hostile publishers (one per vendor, no tacit library) against a team run by tacit team-up.
if(TACIT_WITH_CYCLONEDDS AND TACIT_WITH_FASTDDS AND TARGET tacitd AND TARGET tacit-sim-live)
  add_subdirectory(hostile)
endif()
