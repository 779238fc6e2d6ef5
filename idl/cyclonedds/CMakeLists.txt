# Cyclone DDS: C code from idlc (Cyclone's own CMake function), default extensibility final.
find_package(CycloneDDS REQUIRED)

idlc_generate(TARGET tacit_idl_cyclonedds_gen
  FILES ${TACIT_IDL_FILES}
  INCLUDES ${TACIT_IDL_INCLUDE_DIR}
  DEFAULT_EXTENSIBILITY final)

# idlc_generate makes an INTERFACE library whose sources would be compiled again in every
# consumer; compile them once into a static library instead.
get_target_property(_tacit_cyclonedds_generated tacit_idl_cyclonedds_gen INTERFACE_SOURCES)
add_library(tacit_idl_cyclonedds STATIC ${_tacit_cyclonedds_generated})
add_dependencies(tacit_idl_cyclonedds tacit_idl_cyclonedds_gen_generate)
target_include_directories(tacit_idl_cyclonedds SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tacit_idl_cyclonedds PUBLIC CycloneDDS::ddsc)
