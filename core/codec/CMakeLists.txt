# core/codec: the 128-byte binary form of a TeamEvent (see docs/codec.md). Pure functions of
# their arguments: no I/O, no clock, no global state.
add_library(tacit_core_codec STATIC
  src/codec.cpp
  src/fixed_point.cpp
  src/game_controller.cpp)
add_library(tacit::core_codec ALIAS tacit_core_codec)
target_include_directories(tacit_core_codec PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tacit_core_codec PUBLIC tacit_core_common PRIVATE tacit_warnings)
