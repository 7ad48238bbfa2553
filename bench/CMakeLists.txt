# Benchmarks (make bench). Speeds are reported as ratios to a baseline measured in the same run.
# lookup_bench.cpp compares look-ups with OpenImageIO's TextureSystem, so it links OpenImageIO.
# paint_merge_bench.cpp, atlas_bench.cpp and subdivision_bench.cpp run the tools (build/bin) as processes (tool_process.h) and read their --json.
file(GLOB OCTEX_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
if(OCTEX_BENCH_SOURCES)
  add_executable(octex_bench ${OCTEX_BENCH_SOURCES})
  target_link_libraries(octex_bench PRIVATE octex octex_subdiv benchmark::benchmark TBB::tbb OpenImageIO::OpenImageIO
                                            nlohmann_json::nlohmann_json octex_warnings)
  target_compile_definitions(octex_bench PRIVATE OCTEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 OCTEX_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(octex_bench uv2oct oct-render oct-paint-merge oct2atlas)
endif()
