# Unit tests (GoogleTest, one binary) and command-line tests (shell scripts run by ctest).
include(GoogleTest)
# fuzz/fuzz_entries.cpp: the fuzz targets' entry functions, which fuzz_replay_test.cpp runs on
# every input of tests/fuzz/corpus and tests/fuzz/regressions (oct-sample's PointReader: octex_cli).
file(GLOB OCTEX_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(octex_unit_tests ${OCTEX_UNIT_TESTS} fuzz/fuzz_entries.cpp)
target_include_directories(octex_unit_tests PRIVATE fuzz)
target_link_libraries(octex_unit_tests PRIVATE octex octex_cli octex_subdiv GTest::gtest_main TBB::tbb PkgConfig::XXHASH
  octex_warnings)
target_compile_definitions(octex_unit_tests PRIVATE
  OCTEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OCTEX_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
# Test tools that are not Debian packages (scripts/install-test-tools.sh, run by make deps);
# a test skips what is missing there, with a message.
set(OCTEX_TEST_TOOLS_DIR "${PROJECT_BINARY_DIR}/test-tools" CACHE PATH "test tools installed by make deps")
set(OCTEX_TEST_ENVIRONMENT "OCTEX_GLTF_VALIDATOR=${OCTEX_TEST_TOOLS_DIR}/node_modules/gltf-validator")
# A Debug ASan build runs the asset tests 10-20x slower (Adaptive.WaterBottle and three
# UvBakeMaps tests passed 300 s there): the sanitizer build gets the headroom.
if(OCTEX_SANITIZE)
  set(OCTEX_UNIT_TEST_TIMEOUT 3600)
else()
  set(OCTEX_UNIT_TEST_TIMEOUT 300)
endif()
gtest_discover_tests(octex_unit_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT ${OCTEX_UNIT_TEST_TIMEOUT} ENVIRONMENT "${OCTEX_TEST_ENVIRONMENT}")

# The fixture of the shared command-line conventions (tests/cli/common_conventions.sh,
# signals.sh): a tool over cli/common that is not installed, beside the tools.
add_executable(oct-selftest-cli fixtures/oct-selftest-cli.cpp)
target_link_libraries(oct-selftest-cli PRIVATE octex_cli octex_warnings)
set_target_properties(oct-selftest-cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Each tests/cli/NAME.sh runs with the tools' folder as $1, from the project root.
file(GLOB OCTEX_CLI_TESTS CONFIGURE_DEPENDS cli/*.sh)
foreach(script ${OCTEX_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} ${PROJECT_BINARY_DIR}/bin
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${OCTEX_TEST_ENVIRONMENT}")
  # Sanitizer builds start each tool slowly: the rejection loops need the headroom, and a
  # Debug ASan build runs the work itself 10-20x slower (cli.same_bytes' three adaptive
  # merges took over 1200 s there, 55 s in Release).
  if(OCTEX_SANITIZE)
    set_tests_properties(cli.${name} PROPERTIES TIMEOUT 3600)
  else()
    set_tests_properties(cli.${name} PROPERTIES TIMEOUT 1200)
  endif()
endforeach()
