// oct-paint-merge's cost (issue 14's bench): a 2048x2048 paint merged into
// WaterBottle's depth-10 texture, the tool run as a process with two threads
// (-j 2), as an artist runs it. Set up once, not timed: uv2oct --depth 10, then
// oct-render --view iso --size 2048x2048 --spp 1 --camera-out (the camera the
// paint is painted from), and the paint, made here (RGBA 8-bit PNG): a 50% wash
// over the whole image with three opaque boxes on the bottle (body, label,
// base). Two rows, the same command run twice:
//   oct-paint-merge T.oct --mesh WaterBottle.gltf --camera CAM.json
//       --paint paint.png -o T2.oct -j 2 --json
// The row's time is the process's wall time (manual time). Counters: seconds
// (wall), cpu_seconds (user + system, of the process), peak_MiB (its maximum
// resident set, from wait4), vs_goal_seconds = seconds / 2 and vs_goal_memory =
// peak / 1 GiB (issue 14's goals: both < 1), and the tool's --json
// phase_seconds: read (model, camera, texture), paint (the paint image read and
// projected), blend, cull, write; cells (paint leaves) and leaves_after.
// The machine may be shared: cpu_seconds is the steadier figure.
// Skipped with a message when ../shared/assets/WaterBottle is absent.
#include <benchmark/benchmark.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tool_process.h"

namespace {

namespace fs = std::filesystem;
using octex::bench::Run;
using octex::bench::runProcess;
using octex::bench::tool;

constexpr int kSize = 2048;
constexpr int kDepth = 10;
constexpr double kGoalSeconds = 2.0;
constexpr double kGoalBytes = 1024.0 * 1024.0 * 1024.0;

std::string modelPath() { return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/WaterBottle/WaterBottle.gltf"; }

using PaintSetup = octex::bench::ToolBenchSetup;

/// The paint: a 50% blue wash over the image, opaque red, green and yellow boxes on the bottle.
std::string writePaint(const fs::path& path) {
    OIIO::ImageBuf paint(OIIO::ImageSpec(kSize, kSize, 4, OIIO::TypeDesc::UINT8));
    const float wash[] = {0.2f, 0.4f, 0.9f, 0.5f}, red[] = {1, 0, 0, 1}, green[] = {0, 1, 0, 1},
                yellow[] = {1, 1, 0, 1};
    bool ok = OIIO::ImageBufAlgo::fill(paint, wash);
    // The bottle spans about x 720..1360, y 240..1760 of the iso view.
    ok = ok && OIIO::ImageBufAlgo::fill(paint, red, OIIO::ROI(760, 1100, 300, 700));
    ok = ok && OIIO::ImageBufAlgo::fill(paint, green, OIIO::ROI(1000, 1300, 900, 1200));
    ok = ok && OIIO::ImageBufAlgo::fill(paint, yellow, OIIO::ROI(700, 1000, 1300, 1700));
    if (!ok || !paint.write(path.string())) return "cannot write the paint " + path.string() + ": " + paint.geterror();
    return "";
}

void build(PaintSetup& s) {
    if (!fs::exists(modelPath()))
        return void(s.skip = "WaterBottle is absent (" + modelPath() + "): paint-merge benchmarks skipped");
    for (const char* name : {"uv2oct", "oct-render", "oct-paint-merge"})
        if (!fs::exists(tool(name))) return void(s.skip = tool(name) + " is missing: build the tools first");
    if (!s.makeDir("octex-paint-bench")) return;
    const std::string texture = (s.dir / "T.oct").string();
    Run run = runProcess({tool("uv2oct"), modelPath(), "--depth", std::to_string(kDepth), "-o", texture, "-q"}, s.dir);
    if (!run.error.empty()) return void(s.skip = run.error);
    run = runProcess({tool("oct-render"), modelPath(), "--texture", texture, "--view", "iso", "--size",
                      std::to_string(kSize) + "x" + std::to_string(kSize), "--spp", "1", "--camera-out",
                      (s.dir / "CAM.json").string(), "-o", (s.dir / "view.png").string(), "-q"},
                     s.dir);
    if (!run.error.empty()) return void(s.skip = run.error);
    if (std::string e = writePaint(s.dir / "paint.png"); !e.empty()) return void(s.skip = e);
}

void paintMerge(benchmark::State& state) {
    const PaintSetup& s = octex::bench::sharedSetup<build>();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    for (auto _ : state) {
        const Run run =
            runProcess({tool("oct-paint-merge"), (s.dir / "T.oct").string(), "--mesh", modelPath(), "--camera",
                        (s.dir / "CAM.json").string(), "--paint", (s.dir / "paint.png").string(), "-o",
                        (s.dir / "T2.oct").string(), "-j", "2", "--json", "-q"},
                       s.dir);
        if (!run.error.empty()) return state.SkipWithError(run.error.c_str());
        octex::bench::countRun(state, run);
        state.counters["vs_goal_seconds"] = run.seconds / kGoalSeconds;
        state.counters["vs_goal_memory"] = run.peakBytes / kGoalBytes;
        const std::optional<nlohmann::json> report = octex::bench::countReport(state, run, "oct-paint-merge");
        if (!report) return;
        state.counters["cells"] = (*report)["source"].value("cells", 0.0);
        state.counters["leaves_after"] = report->value("leaves_after", 0.0);
    }
}

const bool registered = octex::bench::registerTwoRuns("paint_merge/waterbottle_d10_2048", paintMerge);

}  // namespace
