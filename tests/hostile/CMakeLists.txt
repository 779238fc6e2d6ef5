# Hostile inputs against a running team (tacit team-up): an out-of-process publisher per vendor,
# built on the vendor's API and types generated here from idl/*.idl (and tacit_team_wide.idl), no
# tacit library; test_hostile runs a team while they attack (docs/reliability.md, "Hostile
# inputs": what is covered).
# Added from tests/CMakeLists.txt only when both vendors are built.
find_package(CycloneDDS REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(TACIT_HOSTILE_IDLC idlc REQUIRED)
find_program(TACIT_FASTDDSGEN fastddsgen REQUIRED)

set(_hostile_idl ${PROJECT_SOURCE_DIR}/idl/tacit_team.idl ${PROJECT_SOURCE_DIR}/idl/tacit_local.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/tacit_team_wide.idl)
# Both generators name their output after the IDL file: one directory per vendor.
set(_hostile_cyclone_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds)
set(_hostile_fastdds_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(_hostile_cyclone_c "")
set(_hostile_fastdds_cxx "")
foreach(_idl IN LISTS _hostile_idl)
  get_filename_component(_name ${_idl} NAME_WE)
  add_custom_command(
    OUTPUT ${_hostile_cyclone_dir}/${_name}.c ${_hostile_cyclone_dir}/${_name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_hostile_cyclone_dir}
    COMMAND ${TACIT_HOSTILE_IDLC} -x final -I ${PROJECT_SOURCE_DIR}/idl -o ${_hostile_cyclone_dir}
            ${_idl}
    DEPENDS ${_idl}
    COMMENT "idlc ${_name}.idl (tests/hostile)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${_hostile_fastdds_dir}/${_name}.h ${_hostile_fastdds_dir}/${_name}.cxx
           ${_hostile_fastdds_dir}/${_name}PubSubTypes.h
           ${_hostile_fastdds_dir}/${_name}PubSubTypes.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_hostile_fastdds_dir}
    COMMAND ${TACIT_FASTDDSGEN} -replace -d ${_hostile_fastdds_dir} -I ${PROJECT_SOURCE_DIR}/idl
            ${_idl}
    DEPENDS ${_idl}
    COMMENT "fastddsgen ${_name}.idl (tests/hostile)"
    VERBATIM)
endforeach()

set(_hostile_c_warnings -Wall -Wextra -Wpedantic $<$<BOOL:${TACIT_WERROR}>:-Werror>)

# Generated code is compiled without our warning flags (as idl/ does).
add_library(hostile_cyclone_types STATIC ${_hostile_cyclone_dir}/tacit_team.c
            ${_hostile_cyclone_dir}/tacit_local.c)
target_include_directories(hostile_cyclone_types SYSTEM PUBLIC ${_hostile_cyclone_dir})
target_link_libraries(hostile_cyclone_types PUBLIC CycloneDDS::ddsc)
# The wide type declares the narrow one's C names: its descriptor is renamed, and the struct
# (the same C layout: the bound is in the descriptor's ops only) stays inside this library.
add_library(hostile_cyclone_wide STATIC ${_hostile_cyclone_dir}/tacit_team_wide.c
            hostile_cyclone_wide.c)
target_include_directories(hostile_cyclone_wide SYSTEM PRIVATE ${_hostile_cyclone_dir})
target_compile_definitions(hostile_cyclone_wide
                           PRIVATE tacit_wire_TeamPacket_desc=hostile_wide_TeamPacket_desc)
target_link_libraries(hostile_cyclone_wide PUBLIC CycloneDDS::ddsc)
set_source_files_properties(hostile_cyclone_wide.c PROPERTIES COMPILE_OPTIONS
                            "${_hostile_c_warnings}")

add_executable(tacit-hostile-cyclone hostile_cyclone.c)
target_link_libraries(tacit-hostile-cyclone PRIVATE hostile_cyclone_types hostile_cyclone_wide m)
target_compile_options(tacit-hostile-cyclone PRIVATE ${_hostile_c_warnings})
set_target_properties(tacit-hostile-cyclone PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

add_library(hostile_fastdds_types STATIC
            ${_hostile_fastdds_dir}/tacit_team.cxx ${_hostile_fastdds_dir}/tacit_teamPubSubTypes.cxx
            ${_hostile_fastdds_dir}/tacit_local.cxx
            ${_hostile_fastdds_dir}/tacit_localPubSubTypes.cxx)
target_include_directories(hostile_fastdds_types SYSTEM PUBLIC ${_hostile_fastdds_dir})
target_link_libraries(hostile_fastdds_types PUBLIC fastrtps fastcdr)
# The wide type's generated C++ has the narrow one's class names: module tacit renamed.
add_library(hostile_fastdds_wide STATIC ${_hostile_fastdds_dir}/tacit_team_wide.cxx
            ${_hostile_fastdds_dir}/tacit_team_widePubSubTypes.cxx hostile_fastdds_wide.cpp)
target_include_directories(hostile_fastdds_wide SYSTEM PRIVATE ${_hostile_fastdds_dir})
target_compile_definitions(hostile_fastdds_wide PRIVATE tacit=hostile_wide)
target_link_libraries(hostile_fastdds_wide PUBLIC fastrtps fastcdr)
set_source_files_properties(hostile_fastdds_wide.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wall;-Wextra;-Wpedantic;$<$<BOOL:${TACIT_WERROR}>:-Werror>")

add_executable(tacit-hostile-fastdds hostile_fastdds.cpp)
target_link_libraries(tacit-hostile-fastdds PRIVATE hostile_fastdds_types hostile_fastdds_wide
                      tacit_warnings)

# One translation unit per file (CI builds with CMAKE_UNITY_BUILD=ON): the wide and the narrow
# generated types must not meet in one unit.
set_target_properties(hostile_cyclone_types hostile_cyclone_wide tacit-hostile-cyclone
                      hostile_fastdds_types hostile_fastdds_wide tacit-hostile-fastdds
                      PROPERTIES UNITY_BUILD OFF)

# The team under attack: label `team` (left out of the ASan suite), RUN_SERIAL like test_team_up.
tacit_add_test(test_hostile SOURCES test_hostile.cpp LIBS tacit_process tacit_core_codec nlohmann_json::nlohmann_json
               LABELS team)
target_include_directories(test_hostile PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../services)
target_compile_definitions(test_hostile PRIVATE TACIT_BIN="$<TARGET_FILE:tacit>"
  TACIT_HOSTILE_CYCLONE="$<TARGET_FILE:tacit-hostile-cyclone>"
  TACIT_HOSTILE_FASTDDS="$<TARGET_FILE:tacit-hostile-fastdds>")
add_dependencies(test_hostile tacit tacitd tacit-sim-live tacit-hostile-cyclone
                 tacit-hostile-fastdds)
