# core/: pure algorithms of the paper. No DDS, no I/O, no threads; time and randomness are
# passed in. One sub-library per concern; tacit::core is all of them.
add_library(tacit_core_common INTERFACE)
target_include_directories(tacit_core_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include> $<INSTALL_INTERFACE:include>)
target_compile_features(tacit_core_common INTERFACE cxx_std_20)

foreach(concern geometry world coordination codec agent)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${concern}/CMakeLists.txt)
    add_subdirectory(${concern})
  endif()
endforeach()

add_library(tacit_core INTERFACE)
add_library(tacit::core ALIAS tacit_core)
target_link_libraries(tacit_core INTERFACE tacit_core_common)
foreach(concern geometry world coordination codec agent)
  if(TARGET tacit_core_${concern})
    target_link_libraries(tacit_core INTERFACE tacit_core_${concern})
  endif()
endforeach()
