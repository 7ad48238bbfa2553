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
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

constexpr int kSize = 2048;
constexpr int kDepth = 10;
constexpr double kGoalSeconds = 2.0;
constexpr double kGoalBytes = 1024.0 * 1024.0 * 1024.0;

std::string modelPath() { return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/WaterBottle/WaterBottle.gltf"; }
std::string tool(const std::string& name) { return std::string(OCTEX_BINARY_DIR) + "/bin/" + name; }

struct Run {
    std::string error;  ///< empty when the process ran and exited 0
    double seconds = 0.0, cpuSeconds = 0.0;
    double peakBytes = 0.0;
    std::string out;  ///< its stdout
};

std::string readAll(const fs::path& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Runs `args` (args[0] the program) with stdout and stderr to files in `dir`:
/// its wall seconds, CPU seconds and peak resident set.
Run runProcess(const std::vector<std::string>& args, const fs::path& dir) {
    Run run;
    const fs::path outPath = dir / "stdout.txt", errPath = dir / "stderr.txt";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
        run.error = "cannot run " + args[0];
        return run;
    }
    int status = 0;
    struct rusage usage {};
    if (wait4(pid, &status, 0, &usage) != pid) {
        run.error = "wait4 failed for " + args[0];
        return run;
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.cpuSeconds = double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec) +
                     double(usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_stime.tv_usec);
    run.peakBytes = double(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
    run.out = readAll(outPath);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string err = readAll(errPath);
        if (err.size() > 400) err = err.substr(err.size() - 400);
        run.error = fs::path(args[0]).filename().string() + " failed (status " + std::to_string(status) + "): " + err;
    }
    return run;
}

struct PaintSetup {
    std::string skip;
    fs::path dir;

    ~PaintSetup() {
        if (!dir.empty()) {
            std::error_code ec;
            fs::remove_all(dir, ec);
        }
    }
};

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
    char pattern[] = "/tmp/octex-paint-bench.XXXXXX";
    if (!::mkdtemp(pattern)) return void(s.skip = "cannot create a temporary folder");
    s.dir = pattern;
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

const PaintSetup& setup() {
    static PaintSetup s;
    static const bool built = (build(s), true);
    (void)built;
    return s;
}

void paintMerge(benchmark::State& state) {
    const PaintSetup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    for (auto _ : state) {
        const Run run =
            runProcess({tool("oct-paint-merge"), (s.dir / "T.oct").string(), "--mesh", modelPath(), "--camera",
                        (s.dir / "CAM.json").string(), "--paint", (s.dir / "paint.png").string(), "-o",
                        (s.dir / "T2.oct").string(), "-j", "2", "--json", "-q"},
                       s.dir);
        if (!run.error.empty()) return state.SkipWithError(run.error.c_str());
        state.SetIterationTime(run.seconds);
        state.counters["seconds"] = run.seconds;
        state.counters["cpu_seconds"] = run.cpuSeconds;
        state.counters["peak_MiB"] = run.peakBytes / (1024.0 * 1024.0);
        state.counters["vs_goal_seconds"] = run.seconds / kGoalSeconds;
        state.counters["vs_goal_memory"] = run.peakBytes / kGoalBytes;
        const nlohmann::json report = nlohmann::json::parse(run.out, nullptr, false);
        if (report.is_discarded() || !report.is_object())
            return state.SkipWithError("oct-paint-merge --json printed no JSON report");
        if (report.contains("phase_seconds"))
            for (const auto& [phase, seconds] : report["phase_seconds"].items())
                state.counters[phase] = seconds.get<double>();
        state.counters["cells"] = report["source"].value("cells", 0.0);
        state.counters["leaves_after"] = report.value("leaves_after", 0.0);
    }
}

const bool registered = [] {
    for (const char* row : {"paint_merge/waterbottle_d10_2048/run1", "paint_merge/waterbottle_d10_2048/run2"})
        benchmark::RegisterBenchmark(row, paintMerge)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);
    return true;
}();

}  // namespace
