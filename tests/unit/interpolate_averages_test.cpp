// interpolateAverages (interpolate_averages.h): the look-up at each leaf's centroid comes back to
// the leaf's average, the texture gets closer to its map on the surface (hard-edged maps, local
// depths with held values, the sample asset), the tree's shape and node values stay, the bytes do
// not depend on the threads, and bad arguments are refused. The bake's centroids
// (bakeUvMapSet) lie in their own leaves, in leaf order.
#include "octex/interpolate_averages.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "octex/adaptive.h"
#include "octex/lookup.h"
#include "octex/uv_bake.h"
#include "uv_map_jobs.h"

using namespace octex;
using namespace octex::uvtest;

namespace {

using Points = std::vector<std::array<double, 3>>;

// The bake of `input` and its centroids.
struct Bake {
    Octree tree;
    Points centroids;
};

Bake bake(const BakeInput& input) {
    Points centroids;
    Result<std::vector<Octree>> trees = bakeUvMapSet({input}, nullptr, {}, &centroids);
    EXPECT_TRUE(trees.isOk()) << trees.status().message();
    return {std::move(trees.value()[0]), std::move(centroids)};
}

Octree interpolated(const Bake& b, InterpolateReport* report = nullptr, const InterpolateOptions& options = {}) {
    Result<Octree> out = interpolateAverages(b.tree, b.centroids, options, report);
    EXPECT_TRUE(out.isOk()) << out.status().message();
    return out.isOk() ? std::move(out).value() : b.tree;
}

// The mean over leaves and RGB channels of |Smooth look-up of `tree` at leaf l's centroid − the
// bake's average of leaf l|, in the sRGB encoding scaled to [0,1], by the real Sampler.
double centroidError(const Octree& tree, const Bake& b) {
    const OctreeAccess access(tree);
    Sampler sampler(access);
    double sum = 0.0;
    size_t n = 0;
    for (size_t l = 0; l < b.centroids.size(); ++l) {
        float got[4], want[4];
        EXPECT_TRUE(sampler.sample(b.centroids[l], Filter::Smooth, got).isOk());
        if (std::isnan(got[0])) continue;
        decodeStoredScaled(b.tree.layout(), b.tree.leafValue(uint32_t(l)), want);
        for (int c = 0; c < 3; ++c) sum += std::abs(double(linearToSrgb(std::clamp(got[c], 0.0f, 1.0f))) - want[c]);
        n += 3;
    }
    return n ? sum / double(n) : 0.0;
}

// Every node's masks, flags and node values.
void expectSameShape(const Octree& a, const Octree& b) {
    ASSERT_EQ(a.nodeCount(), b.nodeCount());
    ASSERT_EQ(a.leafCount(), b.leafCount());
    EXPECT_EQ(cellsOf(a), cellsOf(b));
    for (Octree::NodeIndex n = 0; n < Octree::NodeIndex(a.nodeCount()); ++n) {
        ASSERT_EQ(a.childMask(n), b.childMask(n));
        ASSERT_EQ(a.normalFlags(n), b.normalFlags(n));
        ASSERT_EQ(a.hasHeldValue(n), b.hasHeldValue(n));
        if (a.hasHeldValue(n)) {
            ASSERT_TRUE(std::equal(a.heldValue(n), a.heldValue(n) + a.bytesPerValue(), b.heldValue(n)));
        }
    }
}

}  // namespace

TEST(InterpolateAverages, TheCentroidsOfABakeLieInTheirOwnLeavesInLeafOrder) {
    const LocalJob job;  // mixed depths: leaf order is not the cells' depth-first order
    const Bake b = bake(job.input);
    ASSERT_EQ(b.centroids.size(), b.tree.leafCount());
    ASSERT_GT(b.tree.stats().heldValues, 0u);
    for (size_t l = 0; l < b.centroids.size(); ++l) {
        const auto at = b.tree.locate(b.centroids[l], b.tree.maxDepth());
        ASSERT_TRUE(at && at->kind == Octree::Location::Kind::Leaf)
            << "leaf " << l << " at " << b.centroids[l][0] << " " << b.centroids[l][1] << " " << b.centroids[l][2]
            << " kind " << (at ? int(at->kind) : -1) << " depth " << (at ? at->cell.depth : -1) << " cell "
            << (at ? at->cell.i : 0) << " " << (at ? at->cell.j : 0) << " " << (at ? at->cell.k : 0);
        ASSERT_EQ(b.tree.leafIndex(at->node, at->child), l);
        EXPECT_NEAR(b.centroids[l][2], 0.5, 1e-9);  // on the quads' plane
    }
    // The same points surfaceCentroids gives (adaptive.h), from another rasterization.
    Result<Points> probes = surfaceCentroids(job.input);
    ASSERT_TRUE(probes.isOk()) << probes.status().message();
    ASSERT_EQ(probes.value().size(), b.centroids.size());
    for (size_t l = 0; l < b.centroids.size(); ++l)
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(probes.value()[l][size_t(a)], b.centroids[l][size_t(a)], 1e-9);
}

TEST(InterpolateAverages, TheLookUpAtEachCentroidComesBackToItsAverage) {
    const Job job(quad(), checker(128, 5), 6);
    const Bake b = bake(job.input);
    InterpolateReport report;
    const Octree out = interpolated(b, &report);
    const double before = centroidError(b.tree, b), after = centroidError(out, b);
    std::printf("checker: |look-up at the centroids - averages| %.5f -> %.5f (report %.5f -> %.5f)\n", before, after,
                report.errorBefore, report.errorAfter);
    EXPECT_LT(after, 0.5 * before);
    EXPECT_NEAR(report.errorBefore, before, 0.02 * before);
    EXPECT_NEAR(report.errorAfter, after, 0.05 * before);
    EXPECT_EQ(report.leaves, b.tree.leafCount());
    EXPECT_EQ(report.points + report.unsampled, report.leaves);
    EXPECT_GT(report.points, 0.9 * double(report.leaves));
    expectSameShape(out, b.tree);
}

TEST(InterpolateAverages, AHardEdgedMapGetsCloserToItsMapOnTheSurface) {
    const Job job(quad(), checker(128, 5), 6);
    const Bake b = bake(job.input);
    const double before = lookupError(b.tree, job), after = lookupError(interpolated(b), job);
    std::printf("checker at depth 6: look-up PSNR %.2f -> %.2f dB\n", psnr(before), psnr(after));
    EXPECT_GT(psnr(after), psnr(before) + 1.0);
}

TEST(InterpolateAverages, LocalDepthsGainAndKeepTheirHeldValues) {
    const LocalJob job;
    const Bake b = bake(job.input);
    const Octree out = interpolated(b);
    expectSameShape(out, b.tree);
    const double before = localError(b.tree, job), after = localError(out, job);
    std::printf("local depths: look-up PSNR %.2f -> %.2f dB\n", psnr(before), psnr(after));
    EXPECT_GT(psnr(after), psnr(before) + 1.0);
}

TEST(InterpolateAverages, SampleAssetGains) {
    Result<SampleAsset> asset = makeSampleAsset({256, 3});
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    const Job job(asset.value().mesh, fromImage(asset.value().baseColor), 0);
    const Bake b = bake(job.input);
    const double before = lookupError(b.tree, job), after = lookupError(interpolated(b), job);
    std::printf("sample asset at depth %d: look-up PSNR %.2f -> %.2f dB\n", job.input.depth, psnr(before), psnr(after));
    EXPECT_GT(psnr(after), psnr(before) + 0.5);
}

TEST(InterpolateAverages, AConstantMapAndZeroSweepsKeepTheBytes) {
    TextureMap flat;
    flat.width = flat.height = 8;
    flat.texels.assign(8 * 8 * 4, 0.0f);
    for (size_t p = 0; p < 64; ++p) {
        flat.texels[4 * p] = 0.7f;
        flat.texels[4 * p + 1] = 0.25f;
        flat.texels[4 * p + 2] = 0.05f;
        flat.texels[4 * p + 3] = 1.0f;
    }
    const Job constant(quad(), flat, 6);
    const Bake c = bake(constant.input);
    EXPECT_EQ(interpolated(c), c.tree);

    const Job job(quad(), checker(64, 3), 5);
    const Bake b = bake(job.input);
    InterpolateOptions none;
    none.sweeps = 0;
    InterpolateReport report;
    EXPECT_EQ(interpolated(b, &report, none), b.tree);
    EXPECT_EQ(report.errorBefore, report.errorAfter);
    EXPECT_NE(interpolated(b), b.tree);
}

TEST(InterpolateAverages, SameBytesForAnyThreadCount) {
    const LocalJob job;
    const Bake b = bake(job.input);
    const Octree one = interpolated(b);
    for (int threads : {2, 5}) {
        tbb::task_arena arena(threads);
        arena.execute([&] { EXPECT_EQ(interpolated(b), one) << threads << " threads"; });
    }
}

TEST(InterpolateAverages, RefusesBadArguments) {
    const Job job(quad(), checker(64, 3), 5);
    Bake b = bake(job.input);
    for (int sweeps : {-1, 65}) {
        InterpolateOptions options;
        options.sweeps = sweeps;
        const Result<Octree> out = interpolateAverages(b.tree, b.centroids, options);
        ASSERT_FALSE(out.isOk());
        EXPECT_EQ(out.status().code(), Errc::InvalidArgument);
    }
    b.centroids.pop_back();
    const Result<Octree> out = interpolateAverages(b.tree, b.centroids);
    ASSERT_FALSE(out.isOk());
    EXPECT_EQ(out.status().code(), Errc::InvalidArgument);
    EXPECT_NE(out.status().message().find("centroids"), std::string::npos);
    // A centroid without a look-up (not finite) leaves its leaf as it was.
    b = bake(job.input);
    b.centroids[0] = {NAN, 0.0, 0.0};
    InterpolateReport report;
    const Octree kept = interpolated(b, &report);
    EXPECT_EQ(report.unsampled, 1u);
    EXPECT_TRUE(std::equal(kept.leafValue(0u), kept.leafValue(0u) + kept.bytesPerValue(), b.tree.leafValue(0u)));
}
