// The automatic depth's size budget (gltf_bake.h, UvBakePlan): the leaf
// estimate made before baking is close to the leaves a bake makes, and the
// budget takes the deepest depth whose estimate fits.
#include <gtest/gtest.h>

#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/gltf_write.h"
#include "octex/sample_asset.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

GltfScene sampleScene(ScratchDir& dir) {
    SampleAssetOptions options;
    options.textureSize = 256;
    Result<SampleAsset> asset = makeSampleAsset(options);
    EXPECT_TRUE(asset) << asset.status().message();
    const std::string path = dir.file("sample.gltf");
    EXPECT_TRUE(writeGltf(asset->mesh, asset->baseColor, path));
    return loadGltfScene(path).value();
}

TEST(DepthBudget, TheLeafEstimateIsCloseToTheBake) {
    ScratchDir dir("budget");
    GltfScene scene = sampleScene(dir);
    for (int depth : {5, 6, 7, 8}) {
        GltfScene copy = scene;
        auto job = prepareUvBake(copy, GltfMapRole::BaseColor, depth);
        ASSERT_TRUE(job) << job.status().message();
        const double estimate = estimateLeaves((*job)->input());
        RasterReport raster;
        ASSERT_TRUE(bakeUvMaps((*job)->input(), &raster));
        // Coarse depths have proportionally more cells along edges and corners: 25%; 10% from depth 7.
        EXPECT_NEAR(estimate / double(raster.cells), 1.0, depth >= 7 ? 0.10 : 0.25) << depth;
    }
}

TEST(DepthBudget, TheAutomaticDepthIsTheDeepestWhoseEstimateFits) {
    ScratchDir dir("budget");
    const GltfScene scene = sampleScene(dir);
    GltfScene unbounded = scene;
    UvBakePlan none;
    none.maxRatio2d = 0.0;
    none.localDepths = false;
    auto free = prepareUvBake(unbounded, GltfMapRole::BaseColor, 0, none);
    ASSERT_TRUE(free);
    const DepthBudget& b0 = (*free)->budget;
    EXPECT_FALSE(b0.capped());
    EXPECT_EQ(b0.chosenDepth, (*free)->matchedDepth);
    for (double ratio : {0.05, 0.2, 1.0}) {
        GltfScene copy = scene;
        UvBakePlan plan;
        plan.maxRatio2d = ratio;
        plan.localDepths = false;
        auto job = prepareUvBake(copy, GltfMapRole::BaseColor, 0, plan);
        ASSERT_TRUE(job);
        const DepthBudget& b = (*job)->budget;
        EXPECT_EQ(deepestDepth((*job)->input()), b.chosenDepth);
        EXPECT_EQ(b.wantedDepth, b0.chosenDepth);
        if (b.chosenDepth > 1) {
            EXPECT_LE(b.estimatedBytes, ratio * b.mapBytes) << ratio;
        }
        if (b.capped()) {  // one level deeper would not fit: about 4× the leaves
            EXPECT_GT(b.estimatedBytes * 4.5, ratio * b.mapBytes) << ratio;
        }
    }
    // Local depths: the median's depth at least, the deepest a triangle asks
    // for at most; over the budget the deepest is lowered first.
    GltfScene localScene = scene;
    UvBakePlan localFree;
    localFree.maxRatio2d = 0.0;
    auto local = prepareUvBake(localScene, GltfMapRole::BaseColor, 0, localFree);
    ASSERT_TRUE(local);
    const DepthBudget& l0 = (*local)->budget;
    EXPECT_EQ(l0.baseDepth, (*local)->matchedDepth);
    EXPECT_GE(l0.chosenDepth, l0.baseDepth);
    EXPECT_EQ(deepestDepth((*local)->input()), l0.chosenDepth);
    EXPECT_GE(l0.estimatedBytes, b0.estimatedBytes);
    for (double share : {0.5, 0.9}) {  // a budget between the one-depth and the local estimates
        GltfScene copy = scene;
        UvBakePlan plan;
        plan.maxRatio2d = (b0.estimatedBytes + share * (l0.estimatedBytes - b0.estimatedBytes)) / l0.mapBytes;
        auto job = prepareUvBake(copy, GltfMapRole::BaseColor, 0, plan);
        ASSERT_TRUE(job);
        const DepthBudget& b = (*job)->budget;
        EXPECT_EQ(b.baseDepth, l0.baseDepth) << share;
        EXPECT_LE(b.estimatedBytes, plan.maxRatio2d * b.mapBytes) << share;
        EXPECT_EQ(b.capped(), b.chosenDepth < l0.chosenDepth);
    }
    // --max-depth caps the wanted depth; a given depth ignores both.
    GltfScene capped = scene;
    UvBakePlan plan;
    plan.maxDepth = 3;
    EXPECT_EQ((*prepareUvBake(capped, GltfMapRole::BaseColor, 0, plan))->input().depth, 3);
    GltfScene given = scene;
    plan.maxRatio2d = 1e-9;
    EXPECT_EQ((*prepareUvBake(given, GltfMapRole::BaseColor, 9, plan))->input().depth, 9);
}

}  // namespace
}  // namespace octex
