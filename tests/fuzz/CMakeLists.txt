# libFuzzer targets, one executable per parser (OCTEX_FUZZ; make fuzz-smoke; tests/fuzz/README.md).
# Built with clang: every library gets OCTEX_SANITIZE=fuzzer-no-link,address,undefined (the coverage
# instrumentation and the sanitizers), the targets link libFuzzer's main on top.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OCTEX_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
endif()
if(NOT OCTEX_SANITIZE MATCHES "fuzzer-no-link")
  message(FATAL_ERROR "OCTEX_FUZZ needs OCTEX_SANITIZE=fuzzer-no-link,address,undefined (see make fuzz-smoke)")
endif()

add_library(octex_fuzz_entries STATIC fuzz_entries.cpp checksum_reseal.cpp)
target_include_directories(octex_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octex_fuzz_entries PUBLIC octex octex_cli PRIVATE PkgConfig::XXHASH octex_warnings)

# Every tests/fuzz/NAME_fuzz.cpp is the target fuzz_NAME, its seeds in tests/fuzz/corpus/NAME.
file(GLOB OCTEX_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
add_custom_target(octex_fuzz_targets)
foreach(source ${OCTEX_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE octex_fuzz_entries octex_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(octex_fuzz_targets fuzz_${name})
endforeach()
