// mergeAdaptive (uv2oct --adaptive): flat regions merge, detail stays, look-ups
// at the probes stay within the tolerance of the input texture's, held values
// beside merged leaves, flags kept, tolerance 0, determinism; and the figures
// on the sample asset and WaterBottle (when ../shared/assets is present).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "octex/adaptive.h"
#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/gltf_write.h"
#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/octree.h"
#include "octex/sample_asset.h"
#include "octex/uv_bake.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using V3 = std::array<double, 3>;
using octex::test_support::ScratchDir;

constexpr int kDepth = 6;
constexpr uint32_t kLayer = 29;  // the surface: the plane through the centres of this layer of cells

// A flat surface of leaves at kDepth over i, j in [4, 60): colour(i, j) per cell.
template <typename Colour>
Octree planeTexture(Colour colour) {
    std::vector<LeafSample> leaves;
    for (uint32_t j = 4; j < 60; ++j)
        for (uint32_t i = 4; i < 60; ++i) {
            LeafSample s;
            s.cell = {kDepth, i, j, kLayer};
            const std::array<uint8_t, 3> c = colour(i, j);
            std::copy(c.begin(), c.end(), s.value.begin());
            s.normalFlags = kNormalPosZ;
            leaves.push_back(s);
        }
    Result<Octree> t = buildOctree(ChannelLayout{}, RootCube{}, kDepth, leaves);
    EXPECT_TRUE(t.isOk()) << t.status().message();
    return std::move(t).value();
}

// Constant where i < 32, a checker of single cells where i >= 32.
Octree flatAndChecker() {
    return planeTexture([](uint32_t i, uint32_t j) -> std::array<uint8_t, 3> {
        if (i < 32) return {90, 160, 210};
        return (i + j) & 1u ? std::array<uint8_t, 3>{30, 40, 50} : std::array<uint8_t, 3>{220, 200, 180};
    });
}

// The centres of the tree's leaves (on the surface for planeTexture).
std::vector<V3> leafCentres(const Octree& t) {
    struct V {
        const Octree& t;
        std::vector<V3>& out;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex, int, const CellCoord& c, const uint8_t*) { out.push_back(t.root().cellCenter(c)); }
    };
    std::vector<V3> out;
    t.visitDepthFirst(V{t, out});
    return out;
}

// Smooth look-ups at points, in the stored encoding.
std::vector<float> lookups(const Octree& t, const std::vector<V3>& points) {
    const int ch = t.layout().channels;
    std::vector<float> out(points.size() * size_t(ch));
    const OctreeAccess access(t);
    Sampler s(access);
    for (size_t n = 0; n < points.size(); ++n) {
        EXPECT_TRUE(s.sample(points[n], Filter::Smooth, &out[n * size_t(ch)]).isOk());
        toStoredSpace(t.layout(), &out[n * size_t(ch)]);
    }
    return out;
}

// Per point, the largest channel difference.
std::vector<double> changes(const Octree& a, const Octree& b, const std::vector<V3>& points) {
    const int ch = a.layout().channels;
    const std::vector<float> x = lookups(a, points), y = lookups(b, points);
    std::vector<double> out(points.size(), 0.0);
    for (size_t n = 0; n < points.size(); ++n)
        for (int c = 0; c < ch; ++c) {
            const size_t at = n * size_t(ch) + size_t(c);
            const double d = std::abs(double(x[at]) - double(y[at]));
            out[n] = std::max(out[n], std::isnan(d) ? std::numeric_limits<double>::infinity() : d);
        }
    return out;
}

Octree merge(const Octree& t, const std::vector<V3>& probes, double tolerance, AdaptiveReport* report = nullptr) {
    AdaptiveOptions o;
    o.tolerance = tolerance;
    Result<Octree> r = mergeAdaptive(t, probes, o, report);
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return std::move(r).value();
}

TEST(Adaptive, FlatRegionMergesDetailStays) {
    const Octree in = flatAndChecker();
    const std::vector<V3> probes = leafCentres(in);
    AdaptiveReport report;
    const Octree out = merge(in, probes, kAdaptiveDefaultTolerance, &report);
    EXPECT_EQ(report.leavesBefore, in.leafCount());
    EXPECT_EQ(report.leavesAfter, out.leafCount());
    EXPECT_LT(out.leafCount(), in.leafCount() * 3 / 5);  // the flat half is most of 1/2 of the leaves
    // Every checker leaf is still a leaf at kDepth with its value.
    size_t coarseInFlat = 0;
    for (uint32_t j = 4; j < 60; ++j)
        for (uint32_t i = 4; i < 60; ++i) {
            const Octree::Location in_ = in.locate(CellCoord{kDepth, i, j, kLayer});
            const Octree::Location got = out.locate(CellCoord{kDepth, i, j, kLayer});
            ASSERT_EQ(got.kind, Octree::Location::Kind::Leaf);
            if (i >= 32) {
                EXPECT_EQ(got.cell.depth, kDepth) << i << " " << j;
                EXPECT_TRUE(std::equal(in.leafValue(in_.node, in_.child), in.leafValue(in_.node, in_.child) + 3,
                                       out.leafValue(got.node, got.child)));
            } else if (i >= 8 && i < 28 && j >= 8 && j < 56) {
                coarseInFlat += got.cell.depth < kDepth;
            }
        }
    EXPECT_EQ(coarseInFlat, size_t(20 * 48));  // away from the region's edges every flat leaf merged
    ASSERT_FALSE(report.levels.empty());
    EXPECT_EQ(report.levels[0].depth, kDepth - 1);
    EXPECT_GT(report.levels[0].merged, 0u);
    EXPECT_GT(report.heldValuesAdded, 0u);
}

TEST(Adaptive, LookupsAtProbesWithinTolerance) {
    for (const double tol : {0.5 / 255.0, 1.0 / 255.0, 4.0 / 255.0, 16.0 / 255.0}) {
        // A smooth gradient over the flat half, so that merges are near the bound.
        const Octree in = planeTexture([](uint32_t i, uint32_t j) -> std::array<uint8_t, 3> {
            if (i >= 40) return (i + j) & 1u ? std::array<uint8_t, 3>{0, 0, 0} : std::array<uint8_t, 3>{255, 255, 255};
            return {uint8_t(40 + 2 * i), uint8_t(100 + j), uint8_t(200 - i - j / 2)};
        });
        const std::vector<V3> probes = leafCentres(in);
        AdaptiveReport report;
        const Octree out = merge(in, probes, tol, &report);
        const std::vector<double> d = changes(in, out, probes);
        const double worst = *std::max_element(d.begin(), d.end());
        EXPECT_LE(worst, tol + kAdaptiveFloatSlack) << tol;
        EXPECT_NEAR(report.maxLookupChange, worst, 1e-6);
        if (tol >= 1.0 / 255.0) {
            EXPECT_LT(out.leafCount(), in.leafCount()) << tol;
        }
        // Off the probes (random points of the surface in the covered region),
        // nothing bounds the change; it stays of the order of the tolerance.
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(4.0 / 64.0, 60.0 / 64.0);
        std::vector<V3> points;
        for (int n = 0; n < 4000; ++n) points.push_back({u(rng), u(rng), (kLayer + 0.5) / 64.0});
        const std::vector<double> e = changes(in, out, points);
        const double offWorst = *std::max_element(e.begin(), e.end());
        std::printf("tolerance %.5f: leaves %zu -> %zu, probes max %.5f; random surface points max %.5f\n", tol,
                    in.leafCount(), out.leafCount(), worst, offWorst);
        // Measured: 3.4x the tolerance at 1/255 (a checker of 0 and 255 next to a gradient), 1.5x at 4/255.
        EXPECT_LE(offWorst, 4.0 * tol) << tol;
    }
}

TEST(Adaptive, ToleranceZero) {
    // Any non-constant texture keeps every leaf (and the tree is unchanged).
    std::mt19937 rng(3);
    std::vector<uint8_t> noise(64 * 64);
    for (auto& v : noise) v = uint8_t(rng());
    const Octree varied = planeTexture([&](uint32_t i, uint32_t j) -> std::array<uint8_t, 3> {
        return {uint8_t(100 + (i + j) % 2), 100, noise[j * 64 + i]};
    });
    EXPECT_EQ(merge(varied, leafCentres(varied), 0.0), varied);
    // One code value apart in one channel is a difference too.
    const Octree nearly = planeTexture([](uint32_t i, uint32_t j) -> std::array<uint8_t, 3> {
        return {120, uint8_t(120 + ((i / 2 + j / 2) & 1u)), 120};
    });
    EXPECT_EQ(merge(nearly, leafCentres(nearly), 0.0), nearly);
    // A constant one merges: only the float slack separates it from exact.
    const Octree constant = planeTexture([](uint32_t, uint32_t) -> std::array<uint8_t, 3> { return {7, 77, 177}; });
    AdaptiveReport report;
    const Octree out = merge(constant, leafCentres(constant), 0.0, &report);
    EXPECT_LT(out.leafCount() * 20, constant.leafCount());
    EXPECT_LE(report.maxLookupChange, kAdaptiveFloatSlack);
}

TEST(Adaptive, HeldValuesBesideMergedLeavesAndFlagsKept) {
    const Octree in = flatAndChecker();
    const Octree out = merge(in, leafCentres(in), kAdaptiveDefaultTolerance);
    const std::vector<uint8_t> averages = nodeAverages(in);
    struct V {
        const Octree& in;
        const Octree& out;
        const std::vector<uint8_t>& averages;
        size_t held = 0, beside = 0, near = 0;
        void node(Octree::NodeIndex n, const CellCoord& c) {
            const Octree::Location orig = in.locate(c);
            ASSERT_EQ(orig.kind, Octree::Location::Kind::Node);
            EXPECT_EQ(out.normalFlags(n), in.normalFlags(orig.node));
            bool besideMerged = false, nearMerged = false;
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int64_t i = int64_t(c.i) + dx, j = int64_t(c.j) + dy, k = int64_t(c.k) + dz;
                        const int64_t size = int64_t(1) << c.depth;
                        if (i < 0 || j < 0 || k < 0 || i >= size || j >= size || k >= size) continue;
                        const Octree::Location l =
                            out.locate(CellCoord{c.depth, uint32_t(i), uint32_t(j), uint32_t(k)});
                        if (l.kind != Octree::Location::Kind::Leaf || l.cell.depth == kDepth) continue;
                        besideMerged = besideMerged || l.cell.depth == c.depth;
                        nearMerged = true;
                    }
            if (const uint8_t* h = out.heldValue(n)) {
                ++held;
                EXPECT_TRUE(nearMerged) << c.depth << " " << c.i << " " << c.j << " " << c.k;
                near += nearMerged;
                EXPECT_TRUE(std::equal(h, h + 3, &averages[size_t(orig.node) * 3]));
            }
            if (besideMerged && n != Octree::kRoot) {
                ++beside;
                EXPECT_NE(out.heldValue(n), nullptr) << c.depth << " " << c.i << " " << c.j << " " << c.k;
            }
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    } v{in, out, averages};
    out.visitDepthFirst(v);
    // Every node beside a merged leaf of its depth holds a value; a node holds
    // one only beside a merged leaf (of its depth when it was given, perhaps
    // merged further up since).
    EXPECT_GT(v.beside, 0u);
    EXPECT_GE(v.held, v.beside);
    EXPECT_EQ(v.near, v.held);
}

TEST(Adaptive, DeterministicForThreadsAndProbeOrder) {
    const Octree in = flatAndChecker();
    std::vector<V3> probes = leafCentres(in);
    const Octree a = merge(in, probes, kAdaptiveDefaultTolerance);
    std::mt19937 rng(11);
    std::shuffle(probes.begin(), probes.end(), rng);
    Octree b = in;
    tbb::task_arena one(1);
    one.execute([&] { b = merge(in, probes, kAdaptiveDefaultTolerance); });
    EXPECT_EQ(a, b);
    EXPECT_NE(a, in);
}

TEST(Adaptive, BadTolerance) {
    const Octree in = flatAndChecker();
    for (const double t : {-1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
        AdaptiveOptions o;
        o.tolerance = t;
        Result<Octree> r = mergeAdaptive(in, {}, o);
        ASSERT_FALSE(r.isOk());
        EXPECT_EQ(r.status().code(), Errc::InvalidArgument);
    }
}

// Random points on the input's triangles, area-weighted.
std::vector<V3> surfacePoints(const BakeInput& input, size_t count) {
    std::vector<std::array<V3, 3>> tris;
    std::vector<double> cumulative;
    double total = 0;
    for (const BakePrimitive& p : input.primitives)
        for (const auto& t : p.mesh->triangles) {
            std::array<V3, 3> tri;
            for (int v = 0; v < 3; ++v)
                for (int a = 0; a < 3; ++a) tri[size_t(v)][size_t(a)] = p.mesh->positions[t[size_t(v)]][size_t(a)];
            V3 e1, e2;
            for (size_t a = 0; a < 3; ++a) {
                e1[a] = tri[1][a] - tri[0][a];
                e2[a] = tri[2][a] - tri[0][a];
            }
            const V3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
            total += std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            tris.push_back(tri);
            cumulative.push_back(total);
        }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<V3> out;
    for (size_t n = 0; n < count; ++n) {
        const auto hit = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total);
        const size_t t = size_t(hit - cumulative.begin());
        double a = u(rng), b = u(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        const auto& tri = tris[std::min(t, tris.size() - 1)];
        V3 p;
        for (size_t x = 0; x < 3; ++x) p[x] = tri[0][x] + a * (tri[1][x] - tri[0][x]) + b * (tri[2][x] - tri[0][x]);
        out.push_back(p);
    }
    return out;
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A glTF bake at `depth` (0: matching the texels), its centroids and its adaptive merge, with the figures printed.
void bakeAndMerge(const std::string& gltf, int depth, const char* name) {
    Result<GltfScene> scene = loadGltfScene(gltf);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    Result<std::unique_ptr<UvBakeJob>> job = prepareUvBake(scene.value(), GltfMapRole::BaseColor, depth);
    ASSERT_TRUE(job.isOk()) << job.status().message();
    auto start = std::chrono::steady_clock::now();
    Result<Octree> baked = bakeUvMaps(job.value()->input());
    std::printf("%s: bake %.2f s\n", name, seconds(start));
    start = std::chrono::steady_clock::now();
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    const Octree& in = baked.value();
    Result<std::vector<V3>> probes = surfaceCentroids(job.value()->input());
    ASSERT_TRUE(probes.isOk()) << probes.status().message();
    std::printf("%s: centroids %.2f s\n", name, seconds(start));
    // One probe per leaf, inside its leaf's cell.
    ASSERT_EQ(probes.value().size(), in.leafCount());
    const std::vector<V3> centres = leafCentres(in);
    const double half = in.root().cellEdge(in.maxDepth()) * (0.5 + 1e-6);
    for (size_t n = 0; n < centres.size(); ++n)
        for (int a = 0; a < 3; ++a) ASSERT_LE(std::abs(probes.value()[n][size_t(a)] - centres[n][size_t(a)]), half);
    for (const double tol : {1.0 / 255.0, 4.0 / 255.0}) {
        AdaptiveReport r;
        start = std::chrono::steady_clock::now();
        const Octree out = merge(in, probes.value(), tol, &r);
        const double mergeSeconds = seconds(start);
        EXPECT_LE(r.maxLookupChange, tol + kAdaptiveFloatSlack);
        EXPECT_LT(out.leafCount(), in.leafCount());
        // Random surface points are not probes: measured, bounded loosely.
        const std::vector<double> d = changes(in, out, surfacePoints(job.value()->input(), 100000));
        double worst = 0, sum = 0;
        for (double x : d) worst = std::max(worst, x), sum += x;
        std::printf(
            "%s depth %d tolerance %.5f: leaves %zu -> %zu (%.1f%%), held +%llu; probes max %.5f mean %.6f; "
            "random surface points max %.5f mean %.6f; look-ups for checks %llu; %.2f s\n",
            name, in.maxDepth(), tol, in.leafCount(), out.leafCount(),
            100.0 * double(out.leafCount()) / double(in.leafCount()), (unsigned long long)r.heldValuesAdded,
            r.maxLookupChange, r.meanLookupChange, worst, sum / double(d.size()), (unsigned long long)r.probeChecks,
            mergeSeconds);
        for (const AdaptiveLevel& l : r.levels)
            std::printf(
                "  depth %d: candidates %llu, value test failed %llu, reverted by look-ups %llu, merged %llu, "
                "passes %d\n",
                l.depth, (unsigned long long)l.candidates, (unsigned long long)l.valueRejected,
                (unsigned long long)l.lookupReverted, (unsigned long long)l.merged, l.passes);
        // Measured: 1.5x (sample asset) and 2.0x (WaterBottle) the tolerance at 1/255, 1.2x at 4/255.
        EXPECT_LE(worst, 3.0 * tol);
    }
}

TEST(Adaptive, SampleAsset) {
    ScratchDir dir("adaptive");
    SampleAssetOptions options;
    options.textureSize = 512;
    Result<SampleAsset> asset = makeSampleAsset(options);
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    const std::string path = dir.file("sample.gltf");
    ASSERT_TRUE(writeGltf(asset.value().mesh, asset.value().baseColor, path).isOk());
    bakeAndMerge(path, 8, "sample asset");
}

TEST(Adaptive, WaterBottle) {
    const std::string path = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/WaterBottle/WaterBottle.gltf";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
    bakeAndMerge(path, 8, "WaterBottle");
}

}  // namespace
}  // namespace octex
