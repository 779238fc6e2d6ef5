# Install rules and the CMake package (`find_package(tacit)` → tacit::core). Included from the
# root CMakeLists.txt after every subdirectory, so all targets exist here.
#
# Components: tacit_dev (core libraries, headers, CMake package) and tacit_runtime (programs,
# systemd unit, example configs, vendor XML, shaper profiles, docs). A plain `cmake --install`
# installs both.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TACIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tacit)
set(TACIT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/tacit)

# --- core libraries (exported as tacit::core, tacit::core_<concern>) ---
set(_tacit_core_targets tacit_core_common)
foreach(concern geometry world coordination codec agent)
  if(TARGET tacit_core_${concern})
    list(APPEND _tacit_core_targets tacit_core_${concern})
    set_target_properties(tacit_core_${concern} PROPERTIES EXPORT_NAME core_${concern})
  endif()
endforeach()
set_target_properties(tacit_core_common PROPERTIES EXPORT_NAME core_common)
set_target_properties(tacit_core PROPERTIES EXPORT_NAME core)
# tacit_warnings is a link-only (never compiled-in) dependency of the static core libraries; it
# has to be in the export set for CMake, and carries no flags to consumers.
set_target_properties(tacit_warnings PROPERTIES EXPORT_NAME internal_warnings)
install(TARGETS ${_tacit_core_targets} tacit_core tacit_warnings
  EXPORT tacitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT tacit_dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT tacit_dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(concern common geometry world coordination codec agent)
  if(EXISTS ${PROJECT_SOURCE_DIR}/core/${concern}/include)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/${concern}/include/
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT tacit_dev
      FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
  endif()
endforeach()
install(EXPORT tacitTargets NAMESPACE tacit:: DESTINATION ${TACIT_INSTALL_CMAKEDIR}
  COMPONENT tacit_dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tacitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/tacitConfig.cmake INSTALL_DESTINATION ${TACIT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/tacitConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/tacitConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/tacitConfigVersion.cmake
  DESTINATION ${TACIT_INSTALL_CMAKEDIR} COMPONENT tacit_dev)

# --- programs ---
foreach(program tacitd tacit tacit-exchange tacit-sim tacit-sim-live tacit-bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
      COMPONENT tacit_runtime)
  endif()
endforeach()

# --- data: vendor XML, shaper profiles, docs ---
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/dds/ DESTINATION ${TACIT_INSTALL_DATADIR}/dds
  COMPONENT tacit_runtime FILES_MATCHING PATTERN "*.xml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/shaper/
  DESTINATION ${TACIT_INSTALL_DATADIR}/shaper COMPONENT tacit_runtime
  FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
  COMPONENT tacit_runtime FILES_MATCHING PATTERN "*.md")

# --- example robot configs and the systemd unit: "/usr/local" in them becomes the prefix given
# at install time (cmake --install --prefix X). Configs go to share/tacit/config/; copying them to
# /etc/tacit/robot-<id>.yaml is a documented manual step (docs/tacitd.md). ---
file(GLOB _tacit_example_configs ${PROJECT_SOURCE_DIR}/deploy/config/*.yaml)
set(_tacit_unit ${PROJECT_SOURCE_DIR}/deploy/systemd/tacitd@.service)
install(CODE "
  set(_prefix \"\${CMAKE_INSTALL_PREFIX}\")
  set(_root \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}\")
  foreach(_src ${_tacit_example_configs})
    get_filename_component(_name \"\${_src}\" NAME)
    file(READ \"\${_src}\" _text)
    string(REPLACE \"/usr/local/share/tacit\" \"\${_prefix}/${TACIT_INSTALL_DATADIR}\" _text \"\${_text}\")
    file(WRITE \"\${_root}/${TACIT_INSTALL_DATADIR}/config/\${_name}\" \"\${_text}\")
    message(STATUS \"Installing: \${_root}/${TACIT_INSTALL_DATADIR}/config/\${_name}\")
  endforeach()
  file(READ \"${_tacit_unit}\" _text)
  string(REPLACE \"/usr/local/bin\" \"\${_prefix}/${CMAKE_INSTALL_BINDIR}\" _text \"\${_text}\")
  string(REPLACE \"/usr/local/share/doc/tacit\" \"\${_prefix}/${CMAKE_INSTALL_DOCDIR}\" _text \"\${_text}\")
  file(WRITE \"\${_root}/lib/systemd/system/tacitd@.service\" \"\${_text}\")
  message(STATUS \"Installing: \${_root}/lib/systemd/system/tacitd@.service\")
" COMPONENT tacit_runtime)
