# core/world: the paper's world modelling. Psi (local model: ball Kalman filter, obstacle tracks,
# self-localisation particle filter), delta (teammate models and the self-as-seen model), f (merge
# into the distributed world model: DBSCAN + ball fusion). Pure code: no I/O, no threads; time is
# passed in, randomness comes from an injected tacit::Rng (tacit/core/rng.hpp).
add_library(tacit_core_world STATIC
  src/dbscan.cpp
  src/ball_physics.cpp
  src/ball_filter.cpp
  src/field_landmarks.cpp
  src/obstacle_tracker.cpp
  src/fast_normal.cpp
  src/self_locator.cpp
  src/perception.cpp
  src/local_model.cpp
  src/teammate_model.cpp
  src/world_merge.cpp)
add_library(tacit::core_world ALIAS tacit_core_world)
target_include_directories(tacit_core_world PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tacit_core_world PUBLIC tacit_core_common Eigen3::Eigen
                      PRIVATE tacit_warnings)
target_compile_features(tacit_core_world PUBLIC cxx_std_20)
# `#pragma omp simd` on the particle filter's per-particle loops (no OpenMP runtime: -fopenmp-simd
# only honours the simd pragmas). -fno-trapping-math lets the compiler turn the loops' selects
# (a ? b : c on doubles) into lane-wise blends; tacit enables no floating-point traps, and the flag
# changes no value. The lanes perform the scalar code's operations in its order, so the results
# are the same bit for bit (docs/performance.md, "Simulator").
target_compile_options(tacit_core_world PRIVATE -fopenmp-simd -fno-trapping-math
                       # Clang reports a simd loop it did not vectorise (at -O1 with the
                       # sanitizers of the fuzz build) as a warning; the loop is correct either way.
                       $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)
