# transport/: the narrow Channel interface and its backends (inproc always; Cyclone DDS and
# Fast DDS when enabled). Vendor headers stay inside one source file per vendor.
add_library(tacit_transport
  src/bounded_file.cpp
  src/channel_decorator.cpp
  src/clock.cpp
  src/status.cpp
  src/factory.cpp
  src/inproc.cpp
  src/inproc_local.cpp
  src/local_base.cpp
  src/spl_udp.cpp
  src/udp_socket.cpp)
add_library(tacit::transport ALIAS tacit_transport)
target_include_directories(tacit_transport PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(tacit_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tacit_transport PUBLIC Threads::Threads PRIVATE tacit_warnings)

if(TACIT_WITH_CYCLONEDDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds/CMakeLists.txt)
  add_subdirectory(cyclonedds)
endif()
if(TACIT_WITH_FASTDDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fastdds/CMakeLists.txt)
  add_subdirectory(fastdds)
endif()

# Authenticated team packets (team key, HMAC-SHA-256 via libsodium) and the per-sender sequence
# windows (docs/reliability.md, "Authenticated team packets").
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
target_sources(tacit_transport PRIVATE
  src/sequence_window.cpp
  src/team_key.cpp
  src/auth_channel.cpp)
target_link_libraries(tacit_transport PRIVATE PkgConfig::SODIUM)
