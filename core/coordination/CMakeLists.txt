# core/coordination: tasks/roles and the context provider, the UEM with its V-based filtering and
# refinement and the W correction, Φ (priority greedy and Hungarian), the event policies and the
# budget manager. Pure code: no I/O, no threads, no global state; time is match seconds passed in.
# See docs/coordination.md.
add_library(tacit_core_coordination STATIC
  src/roles.cpp
  src/context.cpp
  src/tasks.cpp
  src/assignment.cpp
  src/utility_matrix.cpp
  src/coordinate.cpp
  src/event_policy.cpp
  src/budget.cpp
  src/striker.cpp)
add_library(tacit::core_coordination ALIAS tacit_core_coordination)
target_include_directories(tacit_core_coordination PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Eigen is public (UtilityMatrix = Eigen::MatrixXd); geometry is public (AsymmetricSite in the
# signatures of the UEM correction and of coordinate()).
target_link_libraries(tacit_core_coordination
  PUBLIC tacit_core_common tacit_core_geometry Eigen3::Eigen
  PRIVATE tacit_warnings)
target_compile_features(tacit_core_coordination PUBLIC cxx_std_20)
