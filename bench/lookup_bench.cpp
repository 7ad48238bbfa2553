// Point look-ups on WaterBottle's surface (issue 4's benchmarks), one thread, the
// same ~1M points in every row, in random order (shuffled) and in coherent order
// (as a scanline renderer visits them: bench/surface_points.h):
//  - octex look-ups from the .octr render file of WaterBottle's uv2oct
//    --match-texels --one-depth texture (every leaf at one depth): smooth (the
//    default filter), nearest, quartic; smooth also from the in-memory tree, and
//    through sampleBatch (one thread: it visits the points along a Morton curve,
//    the sort included in the time);
//  - smooth and quartic from the .octr of uv2oct's default bake (local depths,
//    parts by material: WaterBottle has one, so its texture space is the same),
//    a tree of mixed depths with held values, which takes the general descent
//    (the *_defaults rows);
//  - OpenImageIO TextureSystem bilinear look-ups (no MIP mapping) at the same
//    points' UVs on the same baseColor map, made tiled with maketx (make_texture);
//    and bicubic ones (issue 17's second baseline: the quality class of the C¹
//    B-spline), every octex point row giving vs_oiio_bicubic beside vs_oiio;
//  - every tile of the default bake's .octr decoded (raw and zstd tiles): ns
//    per leaf against the random smooth look-up's ns (issue 17's goal 4);
//  - sampleBatch from the default bake's .octr on 1, 2 and 4 threads (wall
//    clock, the file opened afresh and its tiles loaded by an untimed pass):
//    vs_one_thread (issue 17's goal: >= 1.8 at 2 threads), the machine's
//    cores, and the tile cache's lock acquisitions and waits;
//  - a dense 3D RGB8 array trilinear at the texture's depth (the floor: memory
//    traffic and 8 taps, no sRGB decode), over the leaves' bounding box rather
//    than the whole root cube (WaterBottle at depth 10: 562 MB instead of 3.2 GB);
//    skipped over 4 GB;
//  - filtered look-ups (minification, Sampler::sample with a width) from the
//    same .octr at footprints of 1, 4, 16 and 64 finest cells across (width =
//    k * root.cellEdge(maxDepth); Smooth where it falls back to the point
//    look-up), beside OpenImageIO TextureSystem trilinear-MIP look-ups
//    (bilinear within a level) on the same .tx (maketx makes its MIP levels)
//    with the matching UV footprint: the width times the point's triangle's
//    sqrt(UV area / surface area), isotropic (dsdx = dtdy, dtdx = dsdy = 0);
//  - uv2oct against maketx on that map (one iteration each, one thread, process
//    CPU seconds: decoding the PNG, converting, writing the .tx file / the .oct
//    to memory), with one depth and with uv2oct's defaults (local depths and
//    interpolated values).
// Counters: ns_per_lookup (in the thread's CPU time, as the machine may be shared)
// for every look-up row; vs_oiio = octex / OpenImageIO ns per look-up in the same
// order (issue 4's goals: coherent <= 1.0, random <= 1.5; for the filtered rows,
// octex filtered / OpenImageIO trilinear at the same width and order, issue 11's
// goal <= 1.0 at each width); no_colour = the fraction
// of look-ups that found no colour; levels_reused = the Sampler's neighbourhood
// levels taken from the previous look-up; diff_vs_octex (OpenImageIO rows) = mean
// |OpenImageIO - octex smooth| in the stored encoding, beside diff_t_flipped with
// t = 1 - v: the UV convention check; on the trilinear rows diff_vs_octex is
// against octex filtered at the same width (points with colour), beside
// mip_levels (of the .tx) and footprint_texels (the mean UV footprint in texels).
// Every row is skipped with a message when ../shared/assets/WaterBottle is absent.
#include <benchmark/benchmark.h>
#include <stdlib.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <time.h>

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "octex/gltf_bake.h"
#include "octex/interpolate_averages.h"
#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "surface_points.h"

namespace {

namespace fs = std::filesystem;

constexpr size_t kPoints = size_t(1) << 20;
constexpr uint64_t kPointSeed = 20020721;  // SIGGRAPH 2002
constexpr uint64_t kOrderSeed = 7;
constexpr int kScanlineResolution = 1024;
constexpr size_t kMaxDenseBytes = size_t(4) << 30;
/// The filtered rows' footprints, in finest cells of the texture across.
constexpr int kFootprintCells[] = {1, 4, 16, 64};

std::string modelPath() { return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/WaterBottle/WaterBottle.gltf"; }

/// Everything the rows share, built once (with all cores) on first use.
struct Setup {
    std::string skip;  ///< why the rows cannot run; empty when they can
    fs::path dir;      ///< a temporary folder for the .octr and .tx files
    octex::GltfScene scene;
    std::unique_ptr<octex::UvBakeJob> job;
    std::optional<octex::Octree> tree;  ///< one depth, with mip values (for the .octr)
    std::unique_ptr<octex::OctreeAccess> memory;
    std::unique_ptr<octex::OctrFile> octr;
    std::unique_ptr<octex::OctrFile> defaultsOctr;  ///< uv2oct's default bake
    std::unique_ptr<octex::OctrFile> defaultsZstd;  ///< the same, zstd tiles
    fs::path tx;                                    ///< the baseColor map, tiled by maketx
    std::string mapPath;
    octex::bench::SurfacePoints random, coherent;

    ~Setup() {
        octr.reset();
        if (!dir.empty()) {
            std::error_code ec;
            fs::remove_all(dir, ec);
        }
    }
};

/// How uv2oct bakes: its defaults, or one depth (--one-depth).
octex::UvBakePlan uv2octPlan(bool defaults) {
    octex::UvBakePlan plan;
    plan.parts = octex::PartGrouping::Material;
    plan.localDepths = defaults;
    return plan;
}

/// Writes `tree` (given mip values) as `path` (zstd tiles with `compress`) and opens it; an error message, or "".
std::string writeAndOpen(octex::Octree tree, const fs::path& path, std::unique_ptr<octex::OctrFile>& opened,
                         bool compress = false) {
    octex::computeMipValues(tree);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return "cannot write " + path.string();
    octex::FileOutputStream out(f, path.string());
    octex::OctrWriteOptions options;
    options.compress = compress;
    const octex::Status written = octex::writeOctr(out, tree, "{}", options);
    const octex::Status flushed = out.flush();
    std::fclose(f);
    if (!written) return written.message();
    if (!flushed) return flushed.message();
    auto octr = octex::OctrFile::open(path.string());
    if (!octr) return octr.status().message();
    opened = std::move(octr).value();
    return "";
}

void build(Setup& s) {
    if (!fs::exists(modelPath())) {
        s.skip = "WaterBottle is absent (" + modelPath() + "): lookup benchmarks skipped";
        return;
    }
    char pattern[] = "/tmp/octex-lookup-bench.XXXXXX";
    if (!::mkdtemp(pattern)) {
        s.skip = "cannot create a temporary folder";
        return;
    }
    s.dir = pattern;
    auto scene = octex::loadGltfScene(modelPath());
    if (!scene) return void(s.skip = scene.status().message());
    s.scene = std::move(scene).value();
    octex::GltfScene defaultsScene = s.scene;
    auto job = octex::prepareUvBake(s.scene, octex::GltfMapRole::BaseColor, 0, uv2octPlan(false));
    if (!job) return void(s.skip = job.status().message());
    s.job = std::move(job).value();
    auto tree = octex::bakeUvMaps(s.job->input());
    if (!tree) return void(s.skip = tree.status().message());
    s.tree.emplace(std::move(tree).value());
    octex::computeMipValues(*s.tree);
    s.memory = std::make_unique<octex::OctreeAccess>(*s.tree);
    if (std::string e = writeAndOpen(*s.tree, s.dir / "WaterBottle.octr", s.octr); !e.empty()) return void(s.skip = e);
    auto defaultsJob = octex::prepareUvBake(defaultsScene, octex::GltfMapRole::BaseColor, 0, uv2octPlan(true));
    if (!defaultsJob) return void(s.skip = defaultsJob.status().message());
    if (defaultsScene.bounds.min != s.scene.bounds.min || defaultsScene.bounds.max != s.scene.bounds.max)
        return void(s.skip = "WaterBottle's parts moved: the two bakes' texture spaces differ");
    auto defaultsTree = octex::bakeUvMaps((*defaultsJob)->input());
    if (!defaultsTree) return void(s.skip = defaultsTree.status().message());
    if (std::string e = writeAndOpen(*defaultsTree, s.dir / "defaults-zstd.octr", s.defaultsZstd, true); !e.empty())
        return void(s.skip = e);
    if (std::string e = writeAndOpen(std::move(defaultsTree).value(), s.dir / "defaults.octr", s.defaultsOctr);
        !e.empty())
        return void(s.skip = e);

    const octex::GltfTextureRef* ref = nullptr;
    for (const octex::GltfMaterial& m : s.scene.materials)
        if ((ref = m.map(octex::GltfMapRole::BaseColor))) break;
    if (!ref || ref->imagePath.empty()) return void(s.skip = "WaterBottle has no baseColor image file");
    s.mapPath = ref->imagePath;
    s.tx = s.dir / "baseColor.tx";
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, s.mapPath, s.tx.string(),
                                          OIIO::ImageSpec()))
        return void(s.skip = "maketx failed: " + OIIO::geterror());

    const octex::bench::SurfacePoints points = octex::bench::sampleSurface(s.scene, kPoints, kPointSeed);
    if (points.size() != kPoints) return void(s.skip = "WaterBottle has no textured triangles");
    // The points a renderer's primary rays see, seen from the front (looking
    // down -z, the bottle upright, +y up): the nearest of each pixel, in
    // scanline order; the random order shuffles the same points.
    s.coherent = points.permuted(octex::bench::scanlineOrder(points, {0, 0, -1}, {0, 1, 0}, kScanlineResolution, true));
    s.random = s.coherent.permuted(octex::bench::shuffledOrder(s.coherent.size(), kOrderSeed));
}

const Setup& setup() {
    static Setup s;
    static const bool built = (build(s), true);
    (void)built;
    return s;
}

const octex::bench::SurfacePoints& pointsIn(const Setup& s, bool coherent) { return coherent ? s.coherent : s.random; }

/// ns per look-up of the rows run so far, by "ROW/ORDER" (the ratios read them).
std::map<std::string, double>& measured() {
    static std::map<std::string, double> m;
    return m;
}

/// CPU seconds of the calling thread (or of the process): the machine may be
/// shared, so time spent preempted does not count against a row.
double cpuSeconds(clockid_t clock = CLOCK_THREAD_CPUTIME_ID) {
    timespec t{};
    ::clock_gettime(clock, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

/// Runs `pass` (one look-up per point, returning how many found no colour, or -1
/// when it cannot tell) once untimed to warm caches, then once per iteration;
/// sets the counters (ns_per_lookup in the thread's CPU time).
template <typename Pass>
void timeLookups(benchmark::State& state, const std::string& key, size_t n, Pass&& pass) {
    int64_t noColour = pass();
    double seconds = 0.0;
    for (auto _ : state) {
        const double t0 = cpuSeconds();
        noColour = pass();
        seconds += cpuSeconds() - t0;
    }
    const double ns = seconds * 1e9 / (double(state.iterations()) * double(n));
    measured()[key] = ns;
    state.counters["ns_per_lookup"] = ns;
    if (noColour >= 0) state.counters["no_colour"] = double(noColour) / double(n);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(n));
}

const char* orderName(bool coherent) { return coherent ? "coherent" : "random"; }

/// OpenImageIO's TextureSystem at the points' UVs, no MIP mapping: bilinear
/// (the baseline of issue 4's goals) or bicubic (`bicubic`: the quality class
/// of the C¹ tri-quadratic B-spline, issue 17's second baseline).
void oiioPoint(benchmark::State& state, bool coherent, bool bicubic) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 1024.0f);
    OIIO::TextureSystem::Perthread* thread = ts->get_perthread_info();
    OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(OIIO::ustring(s.tx.string()), thread);
    OIIO::TextureOpt opt;
    opt.interpmode = bicubic ? OIIO::TextureOpt::InterpBicubic : OIIO::TextureOpt::InterpBilinear;
    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;  // glTF's default sampler
    const auto& pts = pointsIn(s, coherent);
    bool failed = false;
    // OpenImageIO's (s, t) = (0, 0) is the image's top-left corner, as glTF's (u, v).
    timeLookups(state, std::string(bicubic ? "oiio-bicubic/" : "oiio/") + orderName(coherent), pts.size(), [&] {
        int64_t none = 0;
        float rgb[3];
        for (const auto& uv : pts.uv) {
            failed |= !ts->texture(handle, thread, opt, uv[0], uv[1], 0, 0, 0, 0, 3, rgb);
            none += std::isnan(rgb[0]);
            benchmark::DoNotOptimize(rgb);
        }
        return none;
    });
    if (failed) state.SkipWithError(("OpenImageIO texture lookup failed: " + ts->geterror()).c_str());
    // Both look up the same colours: OpenImageIO's bilinear value of the map beside
    // octex's smooth value in the stored (sRGB) encoding, mean |difference| over the
    // first points, and the same with t flipped (what a wrong UV convention gives).
    octex::Sampler sampler(*s.memory);
    double diff = 0.0, flipped = 0.0;
    const size_t n = std::min<size_t>(pts.size(), 16384);
    for (size_t i = 0; i < n; ++i) {
        float a[3], b[3], c[4];
        ts->texture(handle, thread, opt, pts.uv[i][0], pts.uv[i][1], 0, 0, 0, 0, 3, a);
        ts->texture(handle, thread, opt, pts.uv[i][0], 1.0f - pts.uv[i][1], 0, 0, 0, 0, 3, b);
        if (!sampler.sample(pts.xyz[i], octex::Filter::Smooth, c)) break;
        octex::toStoredSpace(s.tree->layout(), c);
        for (int ch = 0; ch < 3; ++ch) {
            diff += std::abs(a[ch] - c[ch]) / (3.0 * double(n));
            flipped += std::abs(b[ch] - c[ch]) / (3.0 * double(n));
        }
    }
    state.counters["diff_vs_octex"] = diff;
    state.counters["diff_t_flipped"] = flipped;
    OIIO::TextureSystem::destroy(ts, true);
}

/// vs_oiio and vs_oiio_bicubic: a row's ns per look-up over OpenImageIO's
/// bilinear and bicubic rows' in the same order, where they ran.
void setRatios(benchmark::State& state, bool coherent) {
    for (const auto& [baseline, counter] : {std::pair<std::string, std::string>{"oiio/", "vs_oiio"},
                                            std::pair<std::string, std::string>{"oiio-bicubic/", "vs_oiio_bicubic"}}) {
        const auto found = measured().find(baseline + orderName(coherent));
        if (found != measured().end()) state.counters[counter] = state.counters["ns_per_lookup"] / found->second;
    }
}

/// Which texture a look-up row reads.
enum class Source { Octr, Memory, DefaultsOctr };

void octexLookups(benchmark::State& state, octex::Filter filter, bool coherent, Source source) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    const octex::TextureAccess& access = source == Source::Memory ? static_cast<const octex::TextureAccess&>(*s.memory)
                                         : source == Source::DefaultsOctr ? *s.defaultsOctr
                                                                          : *s.octr;
    const auto& pts = pointsIn(s, coherent);
    octex::Status status;
    octex::SamplerStats stats;
    const char* suffix = source == Source::Memory ? "-memory" : source == Source::DefaultsOctr ? "-defaults" : "";
    timeLookups(state, std::string(octex::toString(filter)) + suffix + "/" + orderName(coherent), pts.size(), [&] {
        octex::Sampler sampler(access);
        int64_t none = 0;
        float rgb[4];
        for (const auto& p : pts.xyz) {
            const octex::Status st = sampler.sample(p, filter, rgb);
            if (!st) status = st;
            none += std::isnan(rgb[0]);
            benchmark::DoNotOptimize(rgb);
        }
        stats = sampler.stats();
        return none;
    });
    if (!status) return state.SkipWithError(status.message().c_str());
    setRatios(state, coherent);
    if (stats.levelsComputed + stats.levelsReused > 0)
        state.counters["levels_reused"] =
            double(stats.levelsReused) / double(stats.levelsComputed + stats.levelsReused);
}

/// The same look-ups through sampleBatch on one thread: the points visited along
/// a Morton curve (the sort counts in the time), the values in the given order.
void octexBatch(benchmark::State& state, bool coherent) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    const auto& pts = pointsIn(s, coherent);
    std::vector<double> xyz;
    for (const auto& p : pts.xyz) xyz.insert(xyz.end(), p.begin(), p.end());
    std::vector<float> out(pts.size() * s.octr->info().layout.channels);
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    octex::Status status;
    timeLookups(state, std::string("smooth-batch/") + orderName(coherent), pts.size(), [&] {
        status = octex::sampleBatch(*s.octr, xyz.data(), pts.size(), octex::Filter::Smooth, out.data());
        benchmark::DoNotOptimize(out.data());
        return int64_t(-1);
    });
    if (!status) return state.SkipWithError(status.message().c_str());
    setRatios(state, coherent);
}

/// sampleBatch on `threads` threads (a oneTBB arena of that many) from the
/// .octr of uv2oct's default bake, opened afresh, in wall-clock time: one
/// pass loads the tiles (untimed), then the timed passes. Counters:
/// ns_per_lookup (wall), cores (of the machine), vs_one_thread (throughput
/// over the 1-thread row's: issue 17's goal >= 1.8 at 2 threads), and the
/// tile cache's lock: acquisitions and waits in the timed passes (a pin of a
/// resident tile takes none) and in the loading pass.
void octexBatchThreads(benchmark::State& state, int threads, bool coherent) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    auto opened = octex::OctrFile::open((s.dir / "defaults.octr").string());
    if (!opened) return state.SkipWithError(opened.status().message().c_str());
    const octex::OctrFile& octr = **opened;
    const auto& pts = pointsIn(s, coherent);
    std::vector<double> xyz;
    for (const auto& p : pts.xyz) xyz.insert(xyz.end(), p.begin(), p.end());
    std::vector<float> out(pts.size() * octr.info().layout.channels);
    tbb::task_arena arena(threads);
    octex::Status status;
    const auto pass = [&] {
        arena.execute([&] {
            status = octex::sampleBatch(octr, xyz.data(), pts.size(), octex::Filter::Smooth, out.data());
        });
        benchmark::DoNotOptimize(out.data());
    };
    pass();
    const octex::OctrCacheStats loaded = octr.cacheStats();
    double seconds = 0.0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        pass();
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (!status) return state.SkipWithError(status.message().c_str());
    const octex::OctrCacheStats after = octr.cacheStats();
    const double ns = seconds * 1e9 / (double(state.iterations()) * double(pts.size()));
    const std::string key = "batch-threads-" + std::to_string(threads) + "/" + orderName(coherent);
    measured()[key] = ns;
    state.counters["ns_per_lookup"] = ns;
    state.counters["threads"] = threads;
    state.counters["cores"] = double(std::thread::hardware_concurrency());
    const auto one = measured().find(std::string("batch-threads-1/") + orderName(coherent));
    if (one != measured().end()) state.counters["vs_one_thread"] = one->second / ns;
    state.counters["lock_acquisitions"] = double(after.lockAcquisitions - loaded.lockAcquisitions);
    state.counters["lock_waits"] = double(after.lockWaits - loaded.lockWaits);
    state.counters["loading_lock_acquisitions"] = double(loaded.lockAcquisitions);
    state.counters["loading_lock_waits"] = double(loaded.lockWaits);
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(pts.size()));
}

/// Every tile of the default bake's .octr decoded and verified as a load does
/// (verifyAllTiles), raw or zstd: decode_ns_per_leaf, and its ratio to the
/// smooth random look-up's ns from the same file (vs_random_lookup: a tile
/// decodes faster than its first look-ups while a leaf costs less than a
/// look-up, issue 17's goal 4).
void tileDecode(benchmark::State& state, bool zstd) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    const octex::OctrFile& octr = zstd ? *s.defaultsZstd : *s.defaultsOctr;
    double seconds = 0.0;
    for (auto _ : state) {
        const double t0 = cpuSeconds();
        const octex::Status verified = octr.verifyAllTiles();
        seconds += cpuSeconds() - t0;
        if (!verified) return state.SkipWithError(verified.message().c_str());
    }
    const double ns = seconds * 1e9 / (double(state.iterations()) * double(octr.header().leafCount));
    state.counters["decode_ns_per_leaf"] = ns;
    state.counters["bytes_per_leaf"] = double(octr.fileBytes()) / double(octr.header().leafCount);
    const auto lookup = measured().find("smooth-defaults/random");
    if (lookup != measured().end()) state.counters["vs_random_lookup"] = ns / lookup->second;
}

/// The filtered rows' footprint: `cells` finest cells of the texture across.
double footprintWidth(const Setup& s, int cells) {
    const octex::TextureInfo& info = s.octr->info();
    return double(cells) * info.root.cellEdge(info.maxDepth);
}

std::string widthName(int cells) { return "w" + std::to_string(cells); }

/// OpenImageIO trilinear-MIP look-ups at the points' UVs with the footprint of
/// the octex filtered rows: `width` texture-space units across the surface is
/// width * uvPerUnit in UV (the point's triangle's scale), isotropic (dsdx =
/// dtdy, dtdx = dsdy = 0).
void oiioTrilinear(benchmark::State& state, int cells, bool coherent) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 1024.0f);
    OIIO::TextureSystem::Perthread* thread = ts->get_perthread_info();
    OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(OIIO::ustring(s.tx.string()), thread);
    int mipLevels = 0, resolution[2] = {0, 0};
    ts->get_texture_info(handle, thread, 0, OIIO::ustring("miplevels"), OIIO::TypeInt, &mipLevels);
    ts->get_texture_info(handle, thread, 0, OIIO::ustring("resolution"), OIIO::TypeDesc(OIIO::TypeDesc::INT, 2),
                         resolution);
    if (mipLevels <= 1) {
        OIIO::TextureSystem::destroy(ts, true);
        return state.SkipWithError("the .tx map has no MIP levels: trilinear look-ups would not filter");
    }
    OIIO::TextureOpt opt;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;  // glTF's default sampler
    const auto& pts = pointsIn(s, coherent);
    const double width = footprintWidth(s, cells);
    std::vector<float> d(pts.size());  // ds = dt of each point, computed before the timing
    double texels = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
        d[i] = float(width * double(pts.uvPerUnit[i]));
        texels += double(d[i]) * double(resolution[0]) / double(pts.size());
    }
    bool failed = false;
    timeLookups(state, "oiio-trilinear-" + widthName(cells) + "/" + orderName(coherent), pts.size(), [&] {
        int64_t none = 0;
        float rgb[3];
        for (size_t i = 0; i < pts.size(); ++i) {
            failed |= !ts->texture(handle, thread, opt, pts.uv[i][0], pts.uv[i][1], d[i], 0, 0, d[i], 3, rgb);
            none += std::isnan(rgb[0]);
            benchmark::DoNotOptimize(rgb);
        }
        return none;
    });
    if (failed) state.SkipWithError(("OpenImageIO texture lookup failed: " + ts->geterror()).c_str());
    // Both average about the same footprint: OpenImageIO's value beside octex's
    // filtered one in the stored (sRGB) encoding, mean |difference| over the first
    // points (the octex rows' counterpart of diff_vs_octex above).
    octex::Sampler sampler(*s.octr);
    double diff = 0.0;
    size_t compared = 0;
    const size_t n = std::min<size_t>(pts.size(), 16384);
    for (size_t i = 0; i < n; ++i) {
        float a[3], c[4];
        ts->texture(handle, thread, opt, pts.uv[i][0], pts.uv[i][1], d[i], 0, 0, d[i], 3, a);
        if (!sampler.sample(pts.xyz[i], width, octex::Filter::Smooth, c)) break;
        if (std::isnan(c[0])) continue;
        octex::toStoredSpace(s.tree->layout(), c);
        for (int ch = 0; ch < 3; ++ch) diff += std::abs(a[ch] - c[ch]) / 3.0;
        ++compared;
    }
    state.counters["diff_vs_octex"] = compared ? diff / double(compared) : 0.0;
    state.counters["mip_levels"] = mipLevels;
    state.counters["footprint_texels"] = texels;
    OIIO::TextureSystem::destroy(ts, true);
}

/// octex filtered look-ups (Sampler::sample with a width, Smooth where it falls
/// back to the point look-up) from the .octr, `cells` finest cells across.
void octexFiltered(benchmark::State& state, int cells, bool coherent) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    const auto& pts = pointsIn(s, coherent);
    const double width = footprintWidth(s, cells);
    octex::Status status;
    octex::SamplerStats stats;
    timeLookups(state, "filtered-" + widthName(cells) + "/" + orderName(coherent), pts.size(), [&] {
        octex::Sampler sampler(*s.octr);
        int64_t none = 0;
        float rgb[4];
        for (const auto& p : pts.xyz) {
            const octex::Status st = sampler.sample(p, width, octex::Filter::Smooth, rgb);
            if (!st) status = st;
            none += std::isnan(rgb[0]);
            benchmark::DoNotOptimize(rgb);
        }
        stats = sampler.stats();
        return none;
    });
    if (!status) return state.SkipWithError(status.message().c_str());
    const auto oiio = measured().find("oiio-trilinear-" + widthName(cells) + "/" + orderName(coherent));
    if (oiio != measured().end()) state.counters["vs_oiio"] = state.counters["ns_per_lookup"] / oiio->second;
    if (stats.levelsComputed + stats.levelsReused > 0)
        state.counters["levels_reused"] =
            double(stats.levelsReused) / double(stats.levelsComputed + stats.levelsReused);
}

/// The texture's leaves as a dense RGB8 array over their bounding box at the leaf depth.
struct DenseGrid {
    octex::RootCube root;
    int depth = 0;
    std::array<int64_t, 3> lo{}, dims{};
    std::vector<uint8_t> rgb;

    size_t index(int64_t i, int64_t j, int64_t k) const {
        return size_t(((k - lo[2]) * dims[1] + (j - lo[1])) * dims[0] + (i - lo[0])) * 3;
    }

    /// Trilinear over the 8 cell centres around p (stored values scaled to [0,1]).
    void sample(const std::array<double, 3>& p, float* out) const {
        int64_t c[3];
        float f[3];
        for (int a = 0; a < 3; ++a) {
            const double u = root.cellUnits(p[size_t(a)], a, depth) - 0.5 - double(lo[size_t(a)]);
            const double fl = std::floor(u);
            c[a] = std::clamp(int64_t(fl), int64_t(0), dims[size_t(a)] - 2);
            f[a] = float(std::clamp(u - double(c[a]), 0.0, 1.0));
        }
        const size_t sx = 3, sy = size_t(dims[0]) * 3, sz = size_t(dims[0] * dims[1]) * 3;
        const uint8_t* b = rgb.data() + size_t((c[2] * dims[1] + c[1]) * dims[0] + c[0]) * 3;
        for (int ch = 0; ch < 3; ++ch) {
            const auto lerp = [](float a, float b2, float t) { return a + (b2 - a) * t; };
            const auto at = [&](size_t off) { return float(b[off + size_t(ch)]); };
            const float x00 = lerp(at(0), at(sx), f[0]), x10 = lerp(at(sy), at(sy + sx), f[0]);
            const float x01 = lerp(at(sz), at(sz + sx), f[0]), x11 = lerp(at(sz + sy), at(sz + sy + sx), f[0]);
            out[ch] = lerp(lerp(x00, x10, f[1]), lerp(x01, x11, f[1]), f[2]) * (1.0f / 255.0f);
        }
    }
};

/// Builds the grid, or says why not (over kMaxDenseBytes, not RGB8).
std::string buildDense(const octex::Octree& tree, DenseGrid& g) {
    if (tree.layout().channels != 3 || tree.layout().type != octex::SampleType::U8)
        return "the dense floor needs an RGB8 texture";
    g.root = tree.root();
    g.depth = tree.stats().deepestLeaf;
    std::array<int64_t, 3> hi{};
    g.lo = {INT64_MAX, INT64_MAX, INT64_MAX};
    hi = {-1, -1, -1};
    struct Bounds {
        DenseGrid& g;
        std::array<int64_t, 3>& hi;
        void node(octex::Octree::NodeIndex, const octex::CellCoord&) {}
        void leaf(octex::Octree::NodeIndex, int, const octex::CellCoord& c, const uint8_t*) {
            const int s = g.depth - c.depth;
            const int64_t l[3] = {int64_t(c.i) << s, int64_t(c.j) << s, int64_t(c.k) << s};
            for (int a = 0; a < 3; ++a) {
                g.lo[size_t(a)] = std::min(g.lo[size_t(a)], l[a]);
                hi[size_t(a)] = std::max(hi[size_t(a)], l[a] + (int64_t(1) << s) - 1);
            }
        }
    };
    tree.visitDepthFirst(Bounds{g, hi});
    for (int a = 0; a < 3; ++a) g.dims[size_t(a)] = std::max<int64_t>(hi[size_t(a)] - g.lo[size_t(a)] + 1, 2);
    const double bytes = double(g.dims[0]) * double(g.dims[1]) * double(g.dims[2]) * 3.0;
    if (bytes > double(kMaxDenseBytes))
        return "the dense floor would need " + std::to_string(uint64_t(bytes / 1e6)) + " MB (over 4 GB): skipped";
    g.rgb.assign(size_t(bytes), 0);
    struct Fill {
        DenseGrid& g;
        void node(octex::Octree::NodeIndex, const octex::CellCoord&) {}
        void leaf(octex::Octree::NodeIndex, int, const octex::CellCoord& c, const uint8_t* v) {
            const int s = g.depth - c.depth;
            const int64_t n = int64_t(1) << s;
            for (int64_t k = 0; k < n; ++k)
                for (int64_t j = 0; j < n; ++j)
                    for (int64_t i = 0; i < n; ++i)
                        std::copy(v, v + 3,
                                  g.rgb.data() + g.index((int64_t(c.i) << s) + i, (int64_t(c.j) << s) + j,
                                                         (int64_t(c.k) << s) + k));
        }
    };
    tree.visitDepthFirst(Fill{g});
    return {};
}

void denseTrilinear(benchmark::State& state, bool coherent) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    static DenseGrid grid;
    static const std::string why = buildDense(*s.tree, grid);
    if (!why.empty()) return state.SkipWithError(why.c_str());
    const auto& pts = pointsIn(s, coherent);
    timeLookups(state, std::string("dense/") + orderName(coherent), pts.size(), [&] {
        float rgb[3];
        for (const auto& p : pts.xyz) {
            grid.sample(p, rgb);
            benchmark::DoNotOptimize(rgb);
        }
        return int64_t(-1);
    });
    state.counters["grid_MB"] = double(grid.rgb.size()) / 1e6;
}

void convertMaketx(benchmark::State& state) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    OIIO::attribute("threads", 1);
    double seconds = 0.0;
    for (auto _ : state) {
        const double t0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, s.mapPath,
                                              (s.dir / "convert.tx").string(), OIIO::ImageSpec()))
            state.SkipWithError(("maketx failed: " + OIIO::geterror()).c_str());
        seconds += cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - t0;
    }
    OIIO::attribute("threads", 0);
    measured()["maketx"] = seconds / double(state.iterations());
    state.counters["seconds"] = measured()["maketx"];
}

void convertUv2oct(benchmark::State& state, bool defaults) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    double seconds = 0.0;
    for (auto _ : state) {
        octex::GltfScene scene = s.scene;  // prepareUvBake may move parts: a copy each time, not timed
        const double t0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        auto job = octex::prepareUvBake(scene, octex::GltfMapRole::BaseColor, 0, uv2octPlan(defaults));
        if (!job) return state.SkipWithError(job.status().message().c_str());
        // The defaults' values are interpolated (uv2oct --values interpolate) at the bake's centroids.
        std::vector<std::array<double, 3>> centroids;
        auto trees = octex::bakeUvMapSet({(*job)->input()}, nullptr, {}, defaults ? &centroids : nullptr);
        if (!trees) return state.SkipWithError(trees.status().message().c_str());
        auto tree = defaults ? octex::interpolateAverages(trees->front(), centroids) : std::move(trees->front());
        if (!tree) return state.SkipWithError(tree.status().message().c_str());
        octex::MemoryOutputStream out;
        const octex::Status written = octex::writeOct(out, *tree, "{}");
        if (!written) return state.SkipWithError(written.message().c_str());
        seconds += cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - t0;
        state.counters["depth"] = tree->maxDepth();
        state.counters["leaves"] = double(tree->leafCount());
    }
    state.counters["seconds"] = seconds / double(state.iterations());
    const auto maketx = measured().find("maketx");
    if (maketx != measured().end()) state.counters["vs_maketx"] = state.counters["seconds"] / maketx->second;
}

// Every map of the model (uv2oct --map all) in one bake against one bake per
// role, both at the defaults and one thread: CPU seconds of prepare, bake and
// write, and their ratio.
void convertAllMaps(benchmark::State& state) {
    const Setup& s = setup();
    if (!s.skip.empty()) return state.SkipWithError(s.skip.c_str());
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
    const std::vector<octex::GltfMapRole> roles = octex::mapRolesOf(s.scene);
    const auto convert = [&](const std::vector<octex::GltfMapRole>& these) -> octex::Result<double> {
        octex::GltfScene scene = s.scene;  // prepareUvBake may move parts: a copy each time, not timed
        const double t0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        OCTEX_ASSIGN_OR_RETURN(auto job, octex::prepareUvBake(scene, these, 0, uv2octPlan(true)));
        OCTEX_ASSIGN_OR_RETURN(const std::vector<octex::Octree> trees, octex::bakeUvMapSet(job->inputs));
        for (const octex::Octree& tree : trees) {
            octex::MemoryOutputStream out;
            OCTEX_RETURN_IF_ERROR(octex::writeOct(out, tree, "{}"));
        }
        return cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - t0;
    };
    for (auto _ : state) {
        const octex::Result<double> together = convert(roles);
        if (!together) return state.SkipWithError(together.status().message().c_str());
        double apart = 0.0;
        for (const octex::GltfMapRole role : roles) {
            const octex::Result<double> one = convert({role});
            if (!one) return state.SkipWithError(one.status().message().c_str());
            apart += *one;
        }
        state.counters["roles"] = double(roles.size());
        state.counters["seconds"] = *together;
        state.counters["seconds_one_by_one"] = apart;
        state.counters["vs_one_by_one"] = *together / apart;
    }
}

const bool registered = [] {
    const auto reg = [](const std::string& name, auto fn) {
        return benchmark::RegisterBenchmark(("lookup/" + name).c_str(), fn)->Unit(benchmark::kMillisecond);
    };
    reg("convert/maketx", convertMaketx)->Iterations(1);
    reg("convert/uv2oct", [](benchmark::State& st) { convertUv2oct(st, false); })->Iterations(1);
    reg("convert/uv2oct_defaults", [](benchmark::State& st) { convertUv2oct(st, true); })->Iterations(1);
    reg("convert/uv2oct_all_maps", convertAllMaps)->Iterations(1);
    for (const bool coherent : {false, true}) {
        const std::string order = orderName(coherent);
        reg("oiio_bilinear/" + order, [coherent](benchmark::State& st) { oiioPoint(st, coherent, false); });
        reg("oiio_bicubic/" + order, [coherent](benchmark::State& st) { oiioPoint(st, coherent, true); });
        reg("octex_smooth_octr/" + order,
            [coherent](benchmark::State& st) { octexLookups(st, octex::Filter::Smooth, coherent, Source::Octr); });
        reg("octex_smooth_octr_defaults/" + order, [coherent](benchmark::State& st) {
            octexLookups(st, octex::Filter::Smooth, coherent, Source::DefaultsOctr);
        });
        reg("octex_smooth_octr_batch/" + order, [coherent](benchmark::State& st) { octexBatch(st, coherent); });
        reg("octex_smooth_memory/" + order,
            [coherent](benchmark::State& st) { octexLookups(st, octex::Filter::Smooth, coherent, Source::Memory); });
        reg("octex_nearest_octr/" + order,
            [coherent](benchmark::State& st) { octexLookups(st, octex::Filter::Nearest, coherent, Source::Octr); });
        reg("octex_quartic_octr/" + order,
            [coherent](benchmark::State& st) { octexLookups(st, octex::Filter::Quartic, coherent, Source::Octr); });
        reg("octex_quartic_octr_defaults/" + order, [coherent](benchmark::State& st) {
            octexLookups(st, octex::Filter::Quartic, coherent, Source::DefaultsOctr);
        });
        reg("dense_trilinear/" + order, [coherent](benchmark::State& st) { denseTrilinear(st, coherent); });
        if (!coherent)
            for (const bool zstd : {false, true})
                reg(std::string("tile_decode/") + (zstd ? "zstd" : "raw"),
                    [zstd](benchmark::State& st) { tileDecode(st, zstd); });
        for (const int threads : {1, 2, 4})
            reg("octex_smooth_octr_defaults_batch_threads/" + std::to_string(threads) + "/" + order,
                [threads, coherent](benchmark::State& st) { octexBatchThreads(st, threads, coherent); })
                ->UseRealTime();
    }
    for (const bool coherent : {false, true}) {
        const std::string order = orderName(coherent);
        for (const int cells : kFootprintCells) {
            reg("oiio_trilinear_" + widthName(cells) + "/" + order,
                [cells, coherent](benchmark::State& st) { oiioTrilinear(st, cells, coherent); });
            reg("octex_filtered_octr_" + widthName(cells) + "/" + order,
                [cells, coherent](benchmark::State& st) { octexFiltered(st, cells, coherent); });
        }
    }
    return true;
}();

}  // namespace
