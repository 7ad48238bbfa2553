// fitUvMaps (uv_fit.h): the fit lowers the error of the Smooth look-up against the map on generated
// textures with hard edges and on the sample asset, keeps the leaves, is the same bytes for any thread
// count, refuses trees it cannot fit; smoothStencilAt is the look-up's stencil.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "octex/lookup.h"
#include "octex/sample_asset.h"
#include "octex/surface_sampling.h"
#include "octex/tree_edit.h"
#include "octex/uv_fit.h"
#include "uv_map_jobs.h"

using namespace octex;
using namespace octex::uvtest;

namespace {

// What a render's pixels see where the map's detail is finer than the cells:
// the mean colour over patches of the quad (of `patches`² in UV, each about a
// cell or two wide). Mean squared error, over the RGB channels in the sRGB
// encoding scaled to [0,1], between each patch's mean linear look-up and the
// map's mean at the same random points, both encoded.
double patchMeanError(const Octree& tree, const Job& job, int patches, int pointsPerPatch = 64) {
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const std::vector<std::array<float, 3>>& p = job.mesh.positions;  // quad()'s four corners
    uint64_t state = 12345;
    auto uniform = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) / double(1ull << 53);
    };
    double sum = 0.0;
    size_t n = 0;
    for (int py = 0; py < patches; ++py)
        for (int px = 0; px < patches; ++px) {
            double got[3] = {0, 0, 0}, want[3] = {0, 0, 0};
            int counted = 0;
            for (int q = 0; q < pointsPerPatch; ++q) {
                const double u = (px + uniform()) / patches, v = (py + uniform()) / patches;
                // quad(): triangle (0, 1, 2) where u >= v, (0, 2, 3) elsewhere, affine in UV.
                const double w[4] = {u >= v ? 1.0 - u : 1.0 - v, u >= v ? u - v : 0.0, u >= v ? v : u,
                                     u >= v ? 0.0 : v - u};
                std::array<double, 3> at{};
                for (int c = 0; c < 4; ++c)
                    for (int a = 0; a < 3; ++a) at[size_t(a)] += w[c] * double(p[size_t(c)][size_t(a)]);
                float look[4], map[4];
                EXPECT_TRUE(sampler.sample(at, Filter::Smooth, look).isOk());
                if (std::isnan(look[0])) continue;
                job.map.sampleBilinear(u, v, WrapMode::Repeat, WrapMode::Repeat, map);
                for (int c = 0; c < 3; ++c) {
                    got[c] += double(look[c]);
                    want[c] += double(map[c]);
                }
                ++counted;
            }
            if (counted == 0) continue;
            for (int c = 0; c < 3; ++c) {
                const double e = double(linearToSrgb(std::clamp(float(got[c] / counted), 0.0f, 1.0f))) -
                                 double(linearToSrgb(std::clamp(float(want[c] / counted), 0.0f, 1.0f)));
                sum += e * e;
                ++n;
            }
        }
    return n ? sum / double(n) : 0.0;
}

}  // namespace

TEST(UvFit, StencilIsTheLookupsOwn) {
    const Job job(quad(), checker(64, 4), 6);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    const Octree& tree = baked.value();
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const int depth = tree.maxDepth();
    for (const SurfacePoint& p : sampleSurfaces({&job.mesh}, 2000, 3)) {
        SmoothStencil stencil;
        ASSERT_TRUE(smoothStencilAt(tree.root(), depth, p.position, stencil));
        double v[3] = {0, 0, 0}, w = 0.0;
        for (int n = 0; n < 27; ++n) {
            const int64_t c[3] = {stencil.centre[0] + n % 3 - 1, stencil.centre[1] + n / 3 % 3 - 1,
                                  stencil.centre[2] + n / 9 - 1};
            const int64_t cells = int64_t(1) << depth;
            if (std::min({c[0], c[1], c[2]}) < 0 || std::max({c[0], c[1], c[2]}) >= cells) continue;
            const Octree::Location at = tree.locate(CellCoord{depth, uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2])});
            if (at.kind != Octree::Location::Kind::Leaf) continue;
            float value[4];
            decodeValue(tree.layout(), tree.leafValue(at.node, at.child), value);
            for (int ch = 0; ch < 3; ++ch) v[ch] += double(stencil.weights[size_t(n)]) * double(value[ch]);
            w += double(stencil.weights[size_t(n)]);
        }
        float got[4];
        ASSERT_TRUE(sampler.sample(p.position, Filter::Smooth, got).isOk());
        const Stencil& last = sampler.lastStencil();
        ASSERT_EQ(last.depth, depth);
        EXPECT_EQ(last.centre, stencil.centre);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(v[ch] / w, double(got[ch]), 2e-6);
    }
}

TEST(UvFit, LowersTheErrorOfAHardEdgedMapAndKeepsTheLeaves) {
    const Job job(quad(), checker(256, 6), 6);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    FitReport report;
    Result<Octree> fitted = fitUvMaps(baked.value(), job.input, {}, &report);
    ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
    EXPECT_EQ(cellsOf(fitted.value()), cellsOf(baked.value()));
    EXPECT_NE(fitted.value(), baked.value());
    // The objective's data term at the fit's own samples...
    EXPECT_LT(report.errorAfter, 0.8 * report.errorBefore) << report.errorBefore << " → " << report.errorAfter;
    // ...and the real look-up at other points of the surface.
    const double before = lookupError(baked.value(), job), after = lookupError(fitted.value(), job);
    std::printf("checker: %llu leaves, %llu samples, %d iterations; look-up PSNR %.2f → %.2f dB\n",
                (unsigned long long)report.leaves, (unsigned long long)report.samples, report.iterations, psnr(before),
                psnr(after));
    EXPECT_GT(psnr(after), psnr(before) + 1.0);
}

TEST(UvFit, DetailFinerThanTheCellsKeepsItsMeanColour) {
    // A checker of 80 squares a side on cells of 1/32: several squares of a
    // dark and a light colour in every cell (a tiled map under the size
    // budget). No spline of these cells reproduces the squares; what a render
    // shows is each region's mean, which the averages hold. The fit must not
    // trade it away: with each residual weighted by the sRGB slope at its own
    // sample's colour, the dark samples (weight up to 12.92², against 0.19 at
    // white) pulled every cell darker than its mean (2.6 dB lost on SheenCloth).
    const Job job(quad(), checker(512, 80), 5);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    Result<Octree> fitted = fitUvMaps(baked.value(), job.input);
    ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
    const double before = patchMeanError(baked.value(), job, 16), after = patchMeanError(fitted.value(), job, 16);
    std::printf("fine checker: patch-mean PSNR %.2f → %.2f dB\n", psnr(before), psnr(after));
    EXPECT_GT(psnr(after), psnr(before) - 0.2);
}

TEST(UvFit, SameBytesForAnyThreadCount) {
    const Job job(quad(), checker(128, 5), 6);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    std::vector<Octree> trees;
    for (int threads : {1, 2, 5}) {
        tbb::task_arena arena(threads);
        arena.execute([&] {
            Result<Octree> fitted = fitUvMaps(baked.value(), job.input);
            ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
            trees.push_back(std::move(fitted).value());
        });
    }
    ASSERT_EQ(trees.size(), 3u);
    EXPECT_EQ(trees[0], trees[1]);
    EXPECT_EQ(trees[0], trees[2]);
}

TEST(UvFit, SampleAssetGains) {
    Result<SampleAsset> asset = makeSampleAsset({256, 3});
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    const Job job(asset.value().mesh, fromImage(asset.value().baseColor), 0);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    FitReport report;
    Result<Octree> fitted = fitUvMaps(baked.value(), job.input, {}, &report);
    ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
    const double before = lookupError(baked.value(), job), after = lookupError(fitted.value(), job);
    std::printf("sample asset: depth %d, %llu leaves, %d iterations; look-up PSNR %.2f → %.2f dB\n", job.input.depth,
                (unsigned long long)report.leaves, report.iterations, psnr(before), psnr(after));
    EXPECT_LT(report.errorAfter, report.errorBefore);
    EXPECT_GT(psnr(after), psnr(before) + 0.5);
}

TEST(UvFit, RefusesTreesItCannotFit) {
    const Job job(quad(), checker(64, 4), 6);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    // Another input's depth (and so root cube).
    Job other(quad(), checker(64, 4), 5);
    EXPECT_FALSE(fitUvMaps(baked.value(), other.input).isOk());
    FitOptions bad;
    bad.lambda = 0.0;
    EXPECT_FALSE(fitUvMaps(baked.value(), job.input, bad).isOk());
}

TEST(UvFit, FitsATreeOfMixedDepths) {
    // A leaf one level up among the one-depth bake's leaves: no longer refused, fitted with the
    // look-up's own stencils (SmoothStoredStencil), the cells kept.
    const Job job(quad(), checker(64, 4), 6);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    std::vector<LeafSample> leaves = collectLeaves(baked.value());
    std::vector<LeafSample> mixed;
    const CellCoord merged = leaves[0].cell.parent();
    for (const LeafSample& l : leaves)
        if (l.cell.parent() != merged) mixed.push_back(l);
    LeafSample up = leaves[0];
    up.cell = merged;
    mixed.push_back(up);
    Result<Octree> tree = buildOctree(baked.value().layout(), baked.value().root(), 6, mixed);
    ASSERT_TRUE(tree.isOk()) << tree.status().message();
    FitReport report;
    Result<Octree> fitted = fitUvMaps(tree.value(), job.input, {}, &report);
    ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
    EXPECT_EQ(cellsOf(fitted.value()), cellsOf(tree.value()));
    EXPECT_LT(report.errorAfter, report.errorBefore);
}

TEST(UvFit, LocalDepthsAreFittedWithTheirHeldValues) {
    const LocalJob job;
    ASSERT_GT(deepestDepth(job.input), job.input.depth + 1);
    Result<Octree> baked = bakeUvMaps(job.input);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    const OctreeStats stats = baked.value().stats();
    ASSERT_GT(stats.heldValues, 0u);
    FitReport report;
    Result<Octree> fitted = fitUvMaps(baked.value(), job.input, {}, &report);
    ASSERT_TRUE(fitted.isOk()) << fitted.status().message();
    EXPECT_EQ(cellsOf(fitted.value()), cellsOf(baked.value()));
    EXPECT_EQ(report.heldValues, stats.heldValues);
    EXPECT_EQ(fitted.value().stats().heldValues, stats.heldValues);
    EXPECT_LT(report.errorAfter, 0.8 * report.errorBefore) << report.errorBefore << " → " << report.errorAfter;
    const double before = localError(baked.value(), job), after = localError(fitted.value(), job);
    std::printf(
        "local depths %d..%d: %llu leaves, %llu held values, %llu samples, %d iterations; look-up PSNR "
        "%.2f → %.2f dB\n",
        job.input.depth, deepestDepth(job.input), (unsigned long long)report.leaves,
        (unsigned long long)report.heldValues, (unsigned long long)report.samples, report.iterations, psnr(before),
        psnr(after));
    EXPECT_GT(psnr(after), psnr(before) + 1.0);

    // The same bytes for any thread count.
    for (int threads : {1, 3}) {
        tbb::task_arena arena(threads);
        arena.execute([&] {
            Result<Octree> again = fitUvMaps(baked.value(), job.input);
            ASSERT_TRUE(again.isOk()) << again.status().message();
            EXPECT_EQ(again.value(), fitted.value()) << threads << " threads";
        });
    }
}
