cmake_minimum_required(VERSION 3.22)
# C is enabled because Cyclone DDS's idlc generates C sources (see docs/dds-interop.md).
project(tacit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TACIT_WITH_CYCLONEDDS "Build the Cyclone DDS transport backend" ON)
option(TACIT_WITH_FASTDDS "Build the Fast DDS transport backend" ON)
option(TACIT_BUILD_TESTS "Build the test suite" ON)
option(TACIT_WERROR "Treat warnings as errors" OFF)
# GNU gold (in binutils, so installed wherever g++ is) links an executable of ours in 25 % (-O2)
# to 75 % (ASan, -g1) of the CPU time of the default ld.bfd; a build links about 100 of them
# (docs/reliability.md, "CI time"). Off, or a compiler that refuses it: the default linker.
option(TACIT_LINK_GOLD "Link with GNU gold (-fuse-ld=gold) when the compiler accepts it" ON)
if(TACIT_LINK_GOLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=gold TACIT_HAVE_GOLD)
  if(TACIT_HAVE_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()
# TACIT_BUILD_FUZZERS (clang, libFuzzer + ASan/UBSan on every target): cmake/fuzz.cmake.
include(cmake/fuzz.cmake)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Math functions do not set errno (nothing here reads it after them): std::sqrt compiles to the
# bare instruction without a call-on-negative branch. Results are bit-identical (IEEE sqrt is
# exact either way); one 20-min tacit-sim match 0.98x the CPU (docs/performance.md, "Simulator").
add_compile_options(-fno-math-errno)

# Warnings for our own targets only (generated vendor code is compiled without them).
add_library(tacit_warnings INTERFACE)
target_compile_options(tacit_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic $<$<BOOL:${TACIT_WERROR}>:-Werror>>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(transport)
add_subdirectory(netem)
add_subdirectory(services)
add_subdirectory(examples)
add_subdirectory(bench)

if(TACIT_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
if(TACIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Install rules and the CMake package (find_package(tacit) → tacit::core): cmake/install.cmake.
include(cmake/install.cmake)
