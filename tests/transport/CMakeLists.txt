tacit_add_test(test_inproc SOURCES test_inproc.cpp LIBS tacit_transport)
tacit_add_test(test_local_inproc SOURCES test_local_inproc.cpp LIBS tacit_transport)
target_include_directories(test_local_inproc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
tacit_add_test(test_bench_support SOURCES test_bench_support.cpp
               LIBS tacit_bench_stats)
# Authenticated team packets and per-sender sequence windows (docs/reliability.md). Before the
# DDS part below, which returns early in builds without a vendor.
tacit_add_test(test_sequence_window SOURCES test_sequence_window.cpp LIBS tacit_transport)
tacit_add_test(test_receive_queue SOURCES test_receive_queue.cpp LIBS tacit_transport)
tacit_add_test(test_bounded_file SOURCES test_bounded_file.cpp LIBS tacit_transport)
tacit_add_test(test_channel_decorator SOURCES test_channel_decorator.cpp LIBS tacit_transport)
tacit_add_test(test_auth_channel SOURCES test_auth_channel.cpp LIBS tacit_transport)
tacit_add_test(test_auth_key SOURCES test_auth_key.cpp LIBS tacit_transport)
# The spl-udp backend on loopback (kernel-chosen free ports per test case).
tacit_add_test(test_spl_udp SOURCES test_spl_udp.cpp LIBS tacit_transport)
if(TARGET tacit_netem)
  tacit_add_test(test_auth_shaped SOURCES test_auth_shaped.cpp LIBS tacit_netem tacit_transport)
endif()

# The DDS backends: real participants, real RTPS on loopback, peers in separate processes.
# Every test case uses its own DDS domain id, at most 100 (see domain_id() in
# support/dds_test_util.hpp), so `ctest -j` runs them in parallel without cross-talk.
set(_tacit_dds_backends "")
if(TACIT_WITH_CYCLONEDDS)
  list(APPEND _tacit_dds_backends cyclonedds)
endif()
if(TACIT_WITH_FASTDDS)
  list(APPEND _tacit_dds_backends fastdds)
endif()
if(NOT _tacit_dds_backends)
  return()
endif()

add_executable(tacit-transport-peer peer/transport_peer.cpp)
target_include_directories(tacit-transport-peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tacit-transport-peer PRIVATE tacit_transport
                      nlohmann_json::nlohmann_json tacit_warnings)

set(_tacit_dds_test_defs
  TACIT_TRANSPORT_PEER="$<TARGET_FILE:tacit-transport-peer>"
  TACIT_DEPLOY_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds")
foreach(_t test_dds_channel test_dds_processes test_dds_scale)
  tacit_add_test(${_t} SOURCES ${_t}.cpp
                 LIBS tacit_transport tacit_process nlohmann_json::nlohmann_json
                 LABELS dds)
  target_include_directories(${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${_t} PRIVATE ${_tacit_dds_test_defs})
  add_dependencies(${_t} tacit-transport-peer)
endforeach()

# Local (unshaped) topics over DDS: tacit-local-peer is the other process.
add_executable(tacit-local-peer peer/local_peer.cpp)
target_include_directories(tacit-local-peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tacit-local-peer PRIVATE tacit_transport
                      nlohmann_json::nlohmann_json tacit_warnings)
tacit_add_test(test_local_dds SOURCES test_local_dds.cpp
               LIBS tacit_transport tacit_process nlohmann_json::nlohmann_json
               LABELS dds)
target_include_directories(test_local_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(test_local_dds PRIVATE ${_tacit_dds_test_defs}
                           TACIT_LOCAL_PEER="$<TARGET_FILE:tacit-local-peer>")
add_dependencies(test_local_dds tacit-local-peer)
# Another framework's publisher: plain C on Cyclone and the idlc types, no tacit library.
if(TACIT_WITH_CYCLONEDDS)
  add_executable(foreign-perception-publisher peer/foreign_perception_publisher.c)
  target_link_libraries(foreign-perception-publisher PRIVATE tacit_idl_cyclonedds)
  target_compile_options(foreign-perception-publisher PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${TACIT_WERROR}>:-Werror>)
  target_compile_definitions(test_local_dds PRIVATE
    TACIT_FOREIGN_PUBLISHER="$<TARGET_FILE:foreign-perception-publisher>")
  add_dependencies(test_local_dds foreign-perception-publisher)
endif()

# Samples that do not deserialize (docs/dds-interop.md): writers of wider types with tacit's type
# names (wide/: one per vendor, no tacit library) against tacit channels of every vendor.
add_subdirectory(wide)
tacit_add_test(test_dds_deserialize SOURCES test_dds_deserialize.cpp
               LIBS tacit_transport tacit_process nlohmann_json::nlohmann_json
               LABELS dds)
target_include_directories(test_dds_deserialize PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(test_dds_deserialize PRIVATE ${_tacit_dds_test_defs})
foreach(_v cyclonedds fastdds)
  if(TARGET tacit-wide-publisher-${_v})
    string(TOUPPER ${_v} _V)
    target_compile_definitions(test_dds_deserialize PRIVATE
      TACIT_WIDE_PUBLISHER_${_V}="$<TARGET_FILE:tacit-wide-publisher-${_v}>")
    add_dependencies(test_dds_deserialize tacit-wide-publisher-${_v})
  endif()
endforeach()

# DDS Security through vendor_xml (docs/reliability.md, "DDS Security"): certificates made with
# the openssl CLI in a temporary directory. Debian installs Cyclone's security plugins outside
# the loader's path (libddsc0debian/), so the test gives their full path.
find_file(TACIT_CYCLONE_SECURITY_AUTH_LIB libdds_security_auth.so
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
        /usr/local/lib /usr/lib)
set(_tacit_cyclone_security_dir "")
if(TACIT_CYCLONE_SECURITY_AUTH_LIB)
  get_filename_component(_tacit_cyclone_security_dir ${TACIT_CYCLONE_SECURITY_AUTH_LIB} DIRECTORY)
endif()
tacit_add_test(test_auth_dds_security SOURCES test_auth_dds_security.cpp
               LIBS tacit_transport tacit_process nlohmann_json::nlohmann_json
               LABELS dds)
target_include_directories(test_auth_dds_security PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(test_auth_dds_security PRIVATE ${_tacit_dds_test_defs}
  TACIT_CYCLONE_SECURITY_DIR="${_tacit_cyclone_security_dir}"
  TACIT_TEST_CYCLONEDDS=$<BOOL:${TACIT_WITH_CYCLONEDDS}>
  TACIT_TEST_FASTDDS=$<BOOL:${TACIT_WITH_FASTDDS}>)
add_dependencies(test_auth_dds_security tacit-transport-peer)
# AuthenticatedChannel over real DDS in one process (signer Cyclone, verifier Fast DDS when both
# are built).
tacit_add_test(test_auth_dds SOURCES test_auth_dds.cpp LIBS tacit_transport LABELS dds)
target_include_directories(test_auth_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(test_auth_dds PRIVATE
  TACIT_TEST_CYCLONEDDS=$<BOOL:${TACIT_WITH_CYCLONEDDS}>
  TACIT_TEST_FASTDDS=$<BOOL:${TACIT_WITH_FASTDDS}>)
