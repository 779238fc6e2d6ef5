# idl/: the DDS wire types. The code of each vendor is generated at build time into its own
# build-tree directory (both generators name their header after the IDL file, so they must not
# share a directory) and compiled into a small static library without our warning flags:
#   tacit_idl_cyclonedds  (idlc, C)            -> ${CMAKE_BINARY_DIR}/idl/cyclonedds/<name>.h
#   tacit_idl_fastdds     (fastddsgen, C++)    -> ${CMAKE_BINARY_DIR}/idl/fastdds/<name>.h
# To add a type: put the .idl file here and append it to TACIT_IDL_FILES. Every type must be
# @final (see tacit_team.idl and docs/dds-interop.md).
set(TACIT_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/tacit_team.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/tacit_local.idl)
set(TACIT_IDL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(TACIT_WITH_CYCLONEDDS)
  add_subdirectory(cyclonedds)
endif()
if(TACIT_WITH_FASTDDS)
  add_subdirectory(fastdds)
endif()
