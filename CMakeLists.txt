# octex: octree textures (Benson & Davis 2002) — library and command-line tools.
cmake_minimum_required(VERSION 3.16)
project(octex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTEX_BUILD_TESTS "Build the tests" ON)
option(OCTEX_BUILD_BENCH "Build the benchmarks" ON)
option(OCTEX_WERROR "Treat warnings as errors" OFF)
option(OCTEX_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; make fuzz-smoke)" OFF)
set(OCTEX_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

# Warnings for our own targets only (third-party headers are SYSTEM includes).
add_library(octex_warnings INTERFACE)
target_compile_options(octex_warnings INTERFACE -Wall -Wextra -Wshadow -Wpedantic
  $<$<BOOL:${OCTEX_WERROR}>:-Werror>)
if(OCTEX_SANITIZE)
  add_compile_options(-fsanitize=${OCTEX_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${OCTEX_SANITIZE})
endif()

add_subdirectory(lib)
add_subdirectory(formats)
add_subdirectory(cli)
if(OCTEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OCTEX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OCTEX_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/Install.cmake)
