# core/geometry: the paper's position generator V (point Voronoi diagram via Boost.Polygon, and the
# Elliptical Line Voronoi Diagram with asymmetric obstacles) and the UEM correction W(v), plus the
# node helpers the coordination module uses. Pure code: no I/O, no threads, no global state.
# See docs/geometry.md.
add_library(tacit_core_geometry STATIC
  src/point_voronoi.cpp
  src/asymmetric_site.cpp
  src/elvd.cpp
  src/elvd_arc_tracer.cpp
  src/elvd_boundary_scan.cpp
  src/elvd_certificate.cpp
  src/elvd_seeds.cpp
  src/elvd_trace.cpp
  src/elvd_triple_solver.cpp
  src/voronoi_correction.cpp
  src/voronoi_nodes.cpp)
add_library(tacit::core_geometry ALIAS tacit_core_geometry)
target_include_directories(tacit_core_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Boost.Polygon is header-only and used only inside src/ (no Boost type in a public header).
target_link_libraries(tacit_core_geometry PUBLIC tacit_core_common PRIVATE Boost::headers
                      tacit_warnings)
target_compile_features(tacit_core_geometry PUBLIC cxx_std_20)
