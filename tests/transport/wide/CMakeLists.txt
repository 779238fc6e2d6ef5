# Writers of wider types with tacit's type names (tacit_wide.idl), one per vendor, no tacit
# library: the peers of test_dds_deserialize. The types are generated as idl/*/CMakeLists.txt
# does, into this directory's build tree (Cyclone: here; Fast DDS: fastdds/, since both
# generators name their header after the IDL file), and compiled without our warning flags.
set(_tacit_wide_idl ${CMAKE_CURRENT_SOURCE_DIR}/tacit_wide.idl)
set(_tacit_wide_c_warnings -Wall -Wextra -Wpedantic $<$<BOOL:${TACIT_WERROR}>:-Werror>)

if(TACIT_WITH_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
  idlc_generate(TARGET tacit_wide_idl_cyclonedds_gen
    FILES ${_tacit_wide_idl}
    DEFAULT_EXTENSIBILITY final)
  get_target_property(_tacit_wide_c tacit_wide_idl_cyclonedds_gen INTERFACE_SOURCES)
  add_executable(tacit-wide-publisher-cyclonedds
    ${CMAKE_CURRENT_SOURCE_DIR}/../peer/wide_publisher_cyclonedds.c ${_tacit_wide_c})
  add_dependencies(tacit-wide-publisher-cyclonedds tacit_wide_idl_cyclonedds_gen_generate)
  target_include_directories(tacit-wide-publisher-cyclonedds SYSTEM PRIVATE
                             ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(tacit-wide-publisher-cyclonedds PRIVATE CycloneDDS::ddsc)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/../peer/wide_publisher_cyclonedds.c
                              PROPERTIES COMPILE_OPTIONS "${_tacit_wide_c_warnings}")
endif()

if(TACIT_WITH_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  set(_tacit_wide_out ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
  set(_tacit_wide_cxx
    ${_tacit_wide_out}/tacit_wide.h
    ${_tacit_wide_out}/tacit_wide.cxx
    ${_tacit_wide_out}/tacit_widePubSubTypes.h
    ${_tacit_wide_out}/tacit_widePubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${_tacit_wide_cxx}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_tacit_wide_out}
    COMMAND ${TACIT_FASTDDSGEN} -replace -d ${_tacit_wide_out} ${_tacit_wide_idl}
    DEPENDS ${_tacit_wide_idl}
    COMMENT "fastddsgen tacit_wide.idl"
    VERBATIM)
  add_library(tacit_wide_idl_fastdds STATIC ${_tacit_wide_cxx})
  target_include_directories(tacit_wide_idl_fastdds SYSTEM PUBLIC ${_tacit_wide_out})
  target_link_libraries(tacit_wide_idl_fastdds PUBLIC fastrtps fastcdr)
  add_executable(tacit-wide-publisher-fastdds
    ${CMAKE_CURRENT_SOURCE_DIR}/../peer/wide_publisher_fastdds.cpp)
  target_link_libraries(tacit-wide-publisher-fastdds PRIVATE tacit_wide_idl_fastdds
                        tacit_warnings)
endif()
