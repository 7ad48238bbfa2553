// oct2atlas's cost (issue 15's bench): FlightHelmet (94,722 triangles) baked
// into an atlas at the defaults (one texel per finest cell, padding 2), the
// tool run as a process with two threads (-j 2). Set up once, not timed:
// uv2oct with its defaults. Two rows, the same command run twice:
//   oct2atlas T.oct --mesh FlightHelmet.gltf -o OUT.gltf -j 2 --json
// The row's time is the process's wall time (manual time). Counters: seconds
// (wall), cpu_seconds, peak_MiB, vs_goal_seconds = seconds / 10 (the goal:
// below 1), the tool's phase_seconds (charts, maps, packing, bake), charts,
// the map size and utilization (the goal: at least 0.70).
// Skipped with a message when ../shared/assets/FlightHelmet is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tool_process.h"

namespace {

namespace fs = std::filesystem;
using octex::bench::Run;
using octex::bench::runProcess;
using octex::bench::tool;

constexpr double kGoalSeconds = 10.0;

std::string modelPath() { return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/FlightHelmet/FlightHelmet.gltf"; }

using AtlasSetup = octex::bench::ToolBenchSetup;

void build(AtlasSetup& s) {
    if (!fs::exists(modelPath()))
        return void(s.skip = "FlightHelmet is absent (" + modelPath() + "): oct2atlas benchmarks skipped");
    for (const char* name : {"uv2oct", "oct2atlas"})
        if (!fs::exists(tool(name))) return void(s.skip = tool(name) + " is missing: build the tools first");
    if (!s.makeDir("octex-atlas-bench")) return;
    const Run run = runProcess({tool("uv2oct"), modelPath(), "-o", (s.dir / "T.oct").string(), "-q"}, s.dir);
    if (!run.error.empty()) s.skip = run.error;
}

void atlas(benchmark::State& state) {
    const AtlasSetup& s = octex::bench::sharedSetup<build>();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    for (auto _ : state) {
        const Run run = runProcess({tool("oct2atlas"), (s.dir / "T.oct").string(), "--mesh", modelPath(), "-o",
                                    (s.dir / "atlas.gltf").string(), "-j", "2", "--json", "-q"},
                                   s.dir);
        if (!run.error.empty()) return state.SkipWithError(run.error.c_str());
        octex::bench::countRun(state, run);
        state.counters["vs_goal_seconds"] = run.seconds / kGoalSeconds;
        const std::optional<nlohmann::json> report = octex::bench::countReport(state, run, "oct2atlas");
        if (!report) return;
        state.counters["charts"] = report->value("charts", 0.0);
        state.counters["size"] = report->value("size", 0.0);
        state.counters["utilization"] = report->value("utilization", 0.0);
    }
}

const bool registered = octex::bench::registerTwoRuns("oct2atlas/flighthelmet_defaults", atlas);

}  // namespace
