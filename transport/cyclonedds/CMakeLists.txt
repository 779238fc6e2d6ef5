# Cyclone DDS backend: compiled into tacit_transport (team and local channels), generated
# types from idl/cyclonedds.
target_sources(tacit_transport PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cyclonedds_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cyclonedds_log_sink.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cyclonedds_transport.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/local_cyclonedds.cpp)
target_include_directories(tacit_transport PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_definitions(tacit_transport PUBLIC TACIT_HAVE_CYCLONEDDS=1)
target_link_libraries(tacit_transport PRIVATE tacit_idl_cyclonedds)
# Never merged in a unity build: see transport/fastdds/CMakeLists.txt.
set_source_files_properties(src/cyclonedds_config.cpp src/cyclonedds_log_sink.cpp
  src/cyclonedds_transport.cpp src/local_cyclonedds.cpp TARGET_DIRECTORY tacit_transport
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
