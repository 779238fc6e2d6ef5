# Fast DDS backend: compiled into tacit_transport (team and local channels), generated
# types from idl/fastdds.
target_sources(tacit_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/fastdds_transport.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/local_fastdds.cpp)
target_compile_definitions(tacit_transport PUBLIC TACIT_HAVE_FASTDDS=1)
target_link_libraries(tacit_transport PRIVATE tacit_idl_fastdds)
# The two vendor backends mirror each other (same anonymous-namespace names: kBackend, to_wire,
# Endpoint, ...) and keep their vendor's headers to one file: never merged in a unity build.
set_source_files_properties(src/fastdds_transport.cpp src/local_fastdds.cpp
  TARGET_DIRECTORY tacit_transport PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
