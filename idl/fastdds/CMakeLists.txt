# Fast DDS: C++ code from fastddsgen (a Java tool), one custom command per IDL file.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(TACIT_FASTDDSGEN fastddsgen REQUIRED)

set(_tacit_fastdds_out ${CMAKE_CURRENT_BINARY_DIR})
set(_tacit_fastdds_generated "")
foreach(_idl IN LISTS TACIT_IDL_FILES)
  get_filename_component(_name ${_idl} NAME_WE)
  set(_outputs
    ${_tacit_fastdds_out}/${_name}.h
    ${_tacit_fastdds_out}/${_name}.cxx
    ${_tacit_fastdds_out}/${_name}PubSubTypes.h
    ${_tacit_fastdds_out}/${_name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${_outputs}
    COMMAND ${TACIT_FASTDDSGEN} -replace -d ${_tacit_fastdds_out} -I ${TACIT_IDL_INCLUDE_DIR}
            ${_idl}
    DEPENDS ${_idl}
    COMMENT "fastddsgen ${_name}.idl"
    VERBATIM)
  list(APPEND _tacit_fastdds_generated ${_outputs})
endforeach()

add_library(tacit_idl_fastdds STATIC ${_tacit_fastdds_generated})
target_include_directories(tacit_idl_fastdds SYSTEM PUBLIC ${_tacit_fastdds_out})
target_link_libraries(tacit_idl_fastdds PUBLIC fastrtps fastcdr)
