// oct-render's cost (issue 5's bench): FlightHelmet rendered from --view iso, unlit, with its
// uv2oct texture at --match-texels (from its .octr, smooth look-ups) and with its own baseColor
// maps through OpenImageIO's TextureSystem (--uv), in the same run, one thread. Counters:
// rays_per_second, and vs_uv = the octree row's time per ray over the --uv row's (the goal:
// <= 1, the octree texture costs no more than the 2D maps). The octree row again on 2 threads,
// in wall-clock time (render_threads/2: vs_one_thread, issue 17's goal >= 1.8, with the
// machine's cores). Skipped with a message when ../shared/assets/FlightHelmet is absent.
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "octex/gltf_bake.h"
#include "octex/mip.h"
#include "octex/octr_file.h"
#include "octex/render.h"
#include "octex/uv_shader.h"

namespace {

namespace fs = std::filesystem;

constexpr int kSize = 512;
constexpr int kSpp = 4;

struct RenderSetup {
    std::string skip;
    fs::path dir;
    octex::GltfScene scene;
    std::optional<octex::RenderScene> render;
    std::unique_ptr<octex::OctrFile> octr;
    std::unique_ptr<octex::SurfaceShader> octree, uv;
    octex::Camera camera;

    ~RenderSetup() {
        octree.reset();
        octr.reset();
        if (!dir.empty()) {
            std::error_code ec;
            fs::remove_all(dir, ec);
        }
    }
};

void build(RenderSetup& s) {
    const std::string model = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/FlightHelmet/FlightHelmet.gltf";
    if (!fs::exists(model)) return void(s.skip = "FlightHelmet is absent (" + model + "): render benchmarks skipped");
    char pattern[] = "/tmp/octex-render-bench.XXXXXX";
    if (!::mkdtemp(pattern)) return void(s.skip = "cannot create a temporary folder");
    s.dir = pattern;
    auto scene = octex::loadGltfScene(model);
    if (!scene) return void(s.skip = scene.status().message());
    s.scene = std::move(scene).value();
    auto job = octex::prepareUvBake(s.scene, octex::GltfMapRole::BaseColor, 0);
    if (!job) return void(s.skip = job.status().message());
    auto tree = octex::bakeUvMaps((*job)->input());
    if (!tree) return void(s.skip = tree.status().message());
    octex::computeMipValues(*tree);
    const fs::path octrPath = s.dir / "FlightHelmet.octr";
    {
        std::FILE* f = std::fopen(octrPath.c_str(), "wb");
        if (!f) return void(s.skip = "cannot write " + octrPath.string());
        octex::FileOutputStream out(f, octrPath.string());
        const octex::Status written = octex::writeOctr(out, *tree, "{}");
        const octex::Status flushed = out.flush();
        std::fclose(f);
        if (!written || !flushed) return void(s.skip = "cannot write the .octr");
    }
    auto octr = octex::OctrFile::open(octrPath.string());
    if (!octr) return void(s.skip = octr.status().message());
    s.octr = std::move(octr).value();

    std::vector<octex::RenderMesh> meshes;
    for (const octex::GltfPrimitive& p : s.scene.primitives)
        meshes.push_back({p.mesh.positions, p.mesh.positions, p.mesh.triangles});
    auto render = octex::RenderScene::build(std::move(meshes));
    if (!render) return void(s.skip = render.status().message());
    s.render.emplace(std::move(render).value());
    auto uv = octex::makeUvShader(s.scene);
    if (!uv) return void(s.skip = uv.status().message());
    s.uv = std::move(uv).value();
    s.octree = octex::makeOctreeShader(*s.octr);
    s.camera = octex::frameView(s.render->bounds(), octex::View::Iso, kSize, kSize);
}

const RenderSetup& setup() {
    static RenderSetup s;
    static const bool built = (build(s), true);
    (void)built;
    return s;
}

std::map<std::string, double>& secondsPerRay() {
    static std::map<std::string, double> m;
    return m;
}

void renderRow(benchmark::State& state, bool octree, int threads = 1) {
    const RenderSetup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    octex::RenderOptions options;
    options.samplesPerPixel = kSpp;
    double seconds = 0.0;
    uint64_t rays = 0;
    for (auto _ : state) {
        octex::RenderStats stats;
        auto image = s.render->render(s.camera, octree ? *s.octree : *s.uv, options, &stats);
        if (!image) return state.SkipWithError(image.status().message().c_str());
        seconds += stats.seconds;
        rays += stats.samples;
        state.counters["no_colour"] = stats.hits ? double(stats.noColour) / double(stats.hits) : 0.0;
    }
    const double perRay = seconds / double(rays);
    state.counters["rays_per_second"] = 1.0 / perRay;
    if (threads > 1) {  // stats.seconds is wall-clock time
        state.counters["threads"] = threads;
        state.counters["cores"] = double(std::thread::hardware_concurrency());
        const auto one = secondsPerRay().find("octree");
        if (one != secondsPerRay().end()) state.counters["vs_one_thread"] = one->second / perRay;
        return;
    }
    secondsPerRay()[octree ? "octree" : "uv"] = perRay;
    const auto uv = secondsPerRay().find("uv");
    if (octree && uv != secondsPerRay().end()) state.counters["vs_uv"] = perRay / uv->second;
}

const bool registered = [] {
    benchmark::RegisterBenchmark("render/flighthelmet_uv", [](benchmark::State& st) { renderRow(st, false); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark("render/flighthelmet_octree", [](benchmark::State& st) { renderRow(st, true); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    benchmark::RegisterBenchmark("render/flighthelmet_octree_threads/2",
                                 [](benchmark::State& st) { renderRow(st, true, 2); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
    return true;
}();

}  // namespace
