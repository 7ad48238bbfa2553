// Running a tool of build/bin as a process, for the benchmarks that time the
// tools as a user runs them (paint_merge_bench.cpp, atlas_bench.cpp): its
// wall and CPU seconds, peak resident set and stdout.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace octex::bench {

struct Run {
    std::string error;  ///< empty when the process ran and exited 0
    double seconds = 0.0, cpuSeconds = 0.0;
    double peakBytes = 0.0;
    std::string out;  ///< its stdout
};

inline std::string readAll(const std::filesystem::path& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// Runs `args` (args[0] the program) with stdout and stderr to files in `dir`:
/// its wall seconds, CPU seconds and peak resident set.
inline Run runProcess(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    Run run;
    const std::filesystem::path outPath = dir / "stdout.txt", errPath = dir / "stderr.txt";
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
        run.error = std::filesystem::path(args[0]).filename().string() + " failed (status " + std::to_string(status) +
                    "): " + err;
    }
    return run;
}

/// A benchmark's inputs, made once: a scratch folder removed at exit, or the
/// reason the rows are skipped.
struct ToolBenchSetup {
    std::string skip;
    std::filesystem::path dir;

    /// Creates the scratch folder /tmp/PREFIX.XXXXXX; false (and `skip` set) when it cannot.
    bool makeDir(const std::string& prefix) {
        std::string pattern = "/tmp/" + prefix + ".XXXXXX";
        if (!::mkdtemp(pattern.data())) {
            skip = "cannot create a temporary folder";
            return false;
        }
        dir = pattern;
        return true;
    }
    ~ToolBenchSetup() {
        if (!dir.empty()) {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    }
};

/// The setup `build` makes, made the first time a row asks for it and shared
/// by the rows of one benchmark (one per `build` function).
template <void (*build)(ToolBenchSetup&)>
const ToolBenchSetup& sharedSetup() {
    static ToolBenchSetup s;
    static const bool built = (build(s), true);
    (void)built;
    return s;
}

/// A tool row's time (the process's wall seconds) and counters seconds,
/// cpu_seconds and peak_MiB, from `run`.
inline void countRun(benchmark::State& state, const Run& run) {
    state.SetIterationTime(run.seconds);
    state.counters["seconds"] = run.seconds;
    state.counters["cpu_seconds"] = run.cpuSeconds;
    state.counters["peak_MiB"] = run.peakBytes / (1024.0 * 1024.0);
}

/// The --json report `run` printed, its phase_seconds made counters; nothing
/// (and the row skipped, naming `toolName`) when it printed no JSON object.
inline std::optional<nlohmann::json> countReport(benchmark::State& state, const Run& run, const std::string& toolName) {
    nlohmann::json report = nlohmann::json::parse(run.out, nullptr, false);
    if (report.is_discarded() || !report.is_object()) {
        state.SkipWithError((toolName + " --json printed no JSON report").c_str());
        return std::nullopt;
    }
    if (report.contains("phase_seconds"))
        for (const auto& [phase, seconds] : report["phase_seconds"].items())
            state.counters[phase] = seconds.get<double>();
    return report;
}

/// Registers rows NAME/run1 and NAME/run2 of `row`, one iteration each,
/// timed by the process: two runs, for a shared machine.
inline bool registerTwoRuns(const std::string& name, void (*row)(benchmark::State&)) {
    for (const char* run : {"/run1", "/run2"})
        benchmark::RegisterBenchmark((name + run).c_str(), row)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->Iterations(1);
    return true;
}

/// The path of a tool in the build's bin folder.
inline std::string tool(const std::string& name) { return std::string(OCTEX_BINARY_DIR) + "/bin/" + name; }

}  // namespace octex::bench
