# Tests of tacit-bench's `core` subcommand: scene generation and a tiny run in-process, and the
# built binary's JSON as a child process.
if(TARGET tacit_bench_core)
  tacit_add_test(test_bench_core SOURCES test_bench_core.cpp
                 LIBS tacit_bench_core tacit_core_codec tacit_process nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bench_core PRIVATE TACIT_BENCH="$<TARGET_FILE:tacit-bench>")
  add_dependencies(test_bench_core tacit-bench)
endif()
# tacit-bench auth (bench/auth/): a tiny in-process run.
if(TARGET tacit_bench_auth)
  tacit_add_test(test_bench_auth SOURCES test_bench_auth.cpp
                 LIBS tacit_bench_auth nlohmann_json::nlohmann_json)
endif()
