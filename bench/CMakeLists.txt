# bench/: tacit-bench (CLI11 subcommands; `transport` is bench/transport, its pong a child
# process: tacit_process, services/process).

add_library(tacit_bench_stats STATIC transport/latency_stats.cpp)
target_include_directories(tacit_bench_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/transport)
target_link_libraries(tacit_bench_stats PRIVATE tacit_warnings)

add_executable(tacit-bench main.cpp transport/transport_bench.cpp)
target_link_libraries(tacit-bench PRIVATE tacit_transport tacit_process tacit_bench_stats
                      CLI11::CLI11 nlohmann_json::nlohmann_json tacit_warnings)
# The shaper (netem/) is optional for the build order of this tree: --shaper needs it.
if(TARGET tacit_netem)
  target_link_libraries(tacit-bench PRIVATE tacit_netem)
  target_compile_definitions(tacit-bench PRIVATE TACIT_BENCH_HAVE_NETEM=1)
endif()

# `core`: per-stage and whole-pipeline timing of the core (bench/core/, docs/performance.md).
add_library(tacit_bench_core STATIC core/core_bench.cpp core/core_scene.cpp core/voronoi_once.cpp)
target_include_directories(tacit_bench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(tacit_bench_core
  PUBLIC tacit_core_agent tacit_core_codec tacit_bench_stats nlohmann_json::nlohmann_json
  PRIVATE tacit_warnings)
target_link_libraries(tacit-bench PRIVATE tacit_bench_core)

# `auth`: cost per packet of signing and verifying team packets (bench/auth/, docs/reliability.md).
add_library(tacit_bench_auth STATIC auth/auth_bench.cpp)
target_include_directories(tacit_bench_auth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/auth)
target_link_libraries(tacit_bench_auth
  PUBLIC tacit_transport tacit_bench_stats nlohmann_json::nlohmann_json
  PRIVATE tacit_warnings)
target_link_libraries(tacit-bench PRIVATE tacit_bench_auth)
