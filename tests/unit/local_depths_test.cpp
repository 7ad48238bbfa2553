// Local depths (uv2oct --match-texels, DESIGN.md §7): each triangle
// rasterized at the depth its own texels ask for (rasterize.h "Several
// depths", uv_bake.h triangleDepths()), held values where depths meet
// (tree_edit.h holdValuesBesideLeaves()), and the gain on a small, densely
// mapped feature.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "octex/lookup.h"
#include "octex/mesh.h"
#include "octex/rasterize.h"
#include "octex/texture_map.h"
#include "octex/tree_edit.h"
#include "octex/uv_bake.h"

namespace octex {
namespace {

using V3 = std::array<double, 3>;

const ChannelLayout kF32{3, SampleType::F32, ColorSpace::Data, Role::Other, false};

// The two triangles of the square [x0, x1] × [y0, y1] at height z.
void addSquare(std::vector<RasterTriangle>& out, double x0, double y0, double x1, double y1, double z) {
    out.push_back({V3{x0, y0, z}, V3{x1, y0, z}, V3{x1, y1, z}});
    out.push_back({V3{x0, y0, z}, V3{x1, y1, z}, V3{x0, y1, z}});
}

// A colour linear in x and y.
void linearColour(const V3& p, float* rgba) {
    rgba[0] = float(0.2 + 0.5 * p[0]);
    rgba[1] = float(0.7 - 0.3 * p[1]);
    rgba[2] = float(0.1 + 0.2 * p[0] + 0.4 * p[1]);
    rgba[3] = 1.0f;
}

// A plane across the unit cube: its left half at depth 5, its right half at depth 7.
RasterInput twoDepthPlane(const ColorSource& colour) {
    RasterInput in;
    in.layout = kF32;
    in.root = RootCube{{0.0, 0.0, 0.0}, 1.0};
    in.depth = 7;
    in.color = &colour;
    const double z = 0.5 + 0.3 / 32.0;  // inside one layer of cells at every depth from 5 on
    for (int row = 0; row < 4; ++row) {
        const double y0 = 0.125 + 0.1875 * row, y1 = y0 + 0.1875;
        addSquare(in.triangles, 0.125, y0, 0.5, y1, z);
        addSquare(in.triangles, 0.5, y0, 0.875, y1, z);
        for (uint8_t d : {5, 5, 7, 7}) in.triangleDepths.push_back(d);
    }
    return in;
}

struct LeafAt {
    CellCoord cell;
    float value[4];
};

std::vector<LeafAt> leavesOf(const Octree& tree) {
    struct Collect {
        const Octree& tree;
        std::vector<LeafAt>& out;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex, int, const CellCoord& cell, const uint8_t* value) {
            LeafAt l{cell, {0, 0, 0, 0}};
            decodeValue(tree.layout(), value, l.value);
            out.push_back(l);
        }
    };
    std::vector<LeafAt> out;
    tree.visitDepthFirst(Collect{tree, out});
    return out;
}

TEST(LocalDepths, EachTriangleAtItsDepthTheFinerWhereTheyShareACell) {
    const FunctionColorSource colour([](const SurfaceSample& s, float* rgba) { linearColour(s.position, rgba); });
    RasterInput in = twoDepthPlane(colour);
    in.surfaces.assign(in.triangles.size(), 0);
    RasterReport report;
    Result<Octree> tree = rasterizeSurface(in, {}, &report);
    ASSERT_TRUE(tree) << tree.status().message();
    const std::vector<LeafAt> leaves = leavesOf(*tree);
    ASSERT_FALSE(leaves.empty());
    uint64_t coarse = 0, fine = 0;
    for (const LeafAt& l : leaves) {
        const V3 lo = tree->root().cellMin(l.cell);
        const double edge = tree->root().cellEdge(l.cell.depth);
        // A depth-7 triangle reaches every cell it has a part in: those are depth 7.
        if (lo[0] >= 0.5) {
            EXPECT_EQ(l.cell.depth, 7) << lo[0];
        } else if (lo[0] + edge <= 0.5 - 1.0 / 32.0) {  // not in a depth-5 cell the fine half touches
            EXPECT_EQ(l.cell.depth, 5) << lo[0];
        }
        EXPECT_GE(l.cell.depth, 5);
        (l.cell.depth == 5 ? coarse : fine) += 1;
    }
    EXPECT_GT(coarse, 0u);
    EXPECT_GT(fine, 0u);
    // The report's area is in cells of the tree's depth, whatever depth each part was baked at.
    ASSERT_EQ(report.surfaceArea.size(), 1u);
    EXPECT_NEAR(report.surfaceArea[0], 0.75 * 0.75 * 128.0 * 128.0, 1e-6);
    // The surface's area is all in the leaves once: a constant colour makes every leaf that colour.
    const FunctionColorSource grey([](const SurfaceSample&, float* rgba) { rgba[0] = rgba[1] = rgba[2] = 0.25f; });
    const RasterInput flat = twoDepthPlane(grey);
    Result<Octree> flatTree = rasterizeSurface(flat, {});
    ASSERT_TRUE(flatTree);
    for (const LeafAt& l : leavesOf(*flatTree)) EXPECT_FLOAT_EQ(l.value[0], 0.25f);
    // A held value on every node beside a shallower leaf, and only there.
    EXPECT_GT(tree->stats().heldValues, 0u);
    Octree copy = *tree;
    EXPECT_EQ(holdValuesBesideLeaves(copy), 0u) << "rasterizeSurface left nodes beside leaves without held values";
}

TEST(LocalDepths, OneDepthForEveryTriangleIsTheOneDepthBake) {
    const FunctionColorSource colour([](const SurfaceSample& s, float* rgba) { linearColour(s.position, rgba); });
    RasterInput in = twoDepthPlane(colour);
    std::fill(in.triangleDepths.begin(), in.triangleDepths.end(), uint8_t(6));
    in.depth = 6;
    Result<Octree> local = rasterizeSurface(in, {});
    in.triangleDepths.clear();
    Result<Octree> uniform = rasterizeSurface(in, {});
    ASSERT_TRUE(local && uniform);
    EXPECT_TRUE(*local == *uniform);
    EXPECT_EQ(local->stats().heldValues, 0u);
}

TEST(LocalDepths, TheLookUpStaysLinearAcrossTheChangeOfDepth) {
    // Cells of a plane crossing them whole hold the colour at their centre, so
    // the B-spline's linear precision (DESIGN.md §3) nearly holds at the
    // change of depth too, given the held values; without them it does not.
    // Not exactly: the plane fills one layer of cells across z, and the
    // layers' coverage differs from depth to depth, so the weights across x
    // vary with z a little (measured: 7.3e-5 with held values, 4.9e-3
    // without, on colours of about 0.5).
    const FunctionColorSource colour([](const SurfaceSample& s, float* rgba) { linearColour(s.position, rgba); });
    const RasterInput in = twoDepthPlane(colour);
    Result<Octree> tree = rasterizeSurface(in, {});
    ASSERT_TRUE(tree);
    const auto worstError = [&](const Octree& t) {
        const OctreeAccess access(t);
        Sampler sampler(access);
        double worst = 0.0;
        const double z = 0.5 + 0.3 / 32.0;
        for (int i = 0; i <= 200; ++i)
            for (double y : {0.4, 0.47, 0.53}) {
                const V3 p{0.3 + 0.4 * i / 200.0, y, z};  // across x = 0.5, two coarse cells from the plane's edges
                float got[3], want[4];
                EXPECT_TRUE(sampler.sample(p, Filter::Smooth, got).isOk());
                linearColour(p, want);
                for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(got[c]) - double(want[c])));
            }
        return worst;
    };
    const double withHeld = worstError(*tree);
    EXPECT_LT(withHeld, 2e-4);
    // The same tree without its held values: the coarse side near the change misses the fine side's colour.
    NodeValues none;
    Result<Octree> bare = rebuildOctree(tree->layout(), tree->root(), tree->maxDepth(), collectLeaves(*tree), none);
    ASSERT_TRUE(bare);
    EXPECT_EQ(bare->stats().heldValues, 0u);
    const double withoutHeld = worstError(*bare);
    EXPECT_GT(withoutHeld, 20.0 * withHeld);
    std::printf("linear colour across depths 5|7: worst error %.2g with held values, %.2g without\n", withHeld,
                withoutHeld);
}

// A map whose left half is a gentle gradient and whose right half is fine detail.
TextureMap featureMap(int size) {
    TextureMap m;
    m.width = m.height = size;
    m.texels.resize(size_t(size) * size_t(size) * 4);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            float* t = &m.texels[(size_t(y) * size_t(size) + size_t(x)) * 4];
            if (x < size / 2) {
                t[0] = 0.2f + 0.4f * float(x) / float(size);
                t[1] = 0.3f + 0.3f * float(y) / float(size);
                t[2] = 0.4f;
            } else {  // an "eye": checker squares of 4 texels and rings
                const bool check = ((x / 4) + (y / 4)) % 2 == 0;
                const double r = std::hypot(x - 0.75 * size, y - 0.5 * size);
                t[0] = check ? 0.9f : 0.05f;
                t[1] = float(0.5 + 0.5 * std::cos(r * 0.6));
                t[2] = check ? 0.1f : 0.8f;
            }
            t[3] = 1.0f;
        }
    return m;
}

TEST(LocalDepths, ASmallDenselyMappedFeatureGetsItsDetail) {
    // A square body (1 × 0.8) mapped to the left half of a 256² map, and a
    // small feature (0.1 × 0.1) mapped to the right half: its texels are ten
    // times finer on the surface, about 3.3 levels deeper.
    const TextureMap map = featureMap(256);
    TriangleMesh body, feature;
    const auto quad = [](TriangleMesh& m, double x0, double y0, double x1, double y1) {
        const float z = 0.5f;
        m.positions = {
            {float(x0), float(y0), z}, {float(x1), float(y0), z}, {float(x1), float(y1), z}, {float(x0), float(y1), z}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
    };
    quad(body, 0.0, 0.0, 1.0, 0.8);
    quad(feature, 0.45, 0.86, 0.55, 0.96);
    const std::vector<std::array<float, 2>> bodyUv = {{0.0f, 1.0f}, {0.5f, 1.0f}, {0.5f, 0.0f}, {0.0f, 0.0f}};
    const std::vector<std::array<float, 2>> featureUv = {{0.5f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.5f, 0.0f}};
    BakeInput in;
    in.materials.push_back(BakeMaterial{
        &map, WrapMode::ClampToEdge, WrapMode::ClampToEdge, {1, 1, 1, 1}, {0, 0, 0, 0}});
    BakePrimitive p;
    p.mesh = &body;
    p.uvs = &bodyUv;
    in.primitives.push_back(p);
    p.mesh = &feature;
    p.uvs = &featureUv;
    p.surface = 1;
    in.primitives.push_back(p);
    in.layout = {3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};
    in.depth = depthMatchingTexels(medianTexelSize(in), 1.0);
    in.root = RootCube::around({0.0, 0.0, 0.5}, {1.0, 0.96, 0.5}, in.depth);

    BakeInput local = in;
    local.localDepthLimit = kMaxDepth;
    const std::vector<uint8_t> depths = triangleDepths(local);
    ASSERT_EQ(depths.size(), 4u);
    EXPECT_EQ(depths[0], in.depth);
    EXPECT_EQ(depths[1], in.depth);
    EXPECT_EQ(depths[2], depths[3]);
    EXPECT_GE(int(depths[2]), in.depth + 3);
    EXPECT_EQ(deepestDepth(local), int(depths[2]));
    EXPECT_TRUE(triangleDepths(in).empty());

    // The feature's error: Smooth look-ups against the map's own bilinear
    // colour at points of the feature, in 8-bit sRGB code values.
    const auto psnr = [&](const Octree& tree, double x0, double x1, double y0, double y1,
                          const std::vector<std::array<float, 2>>& uvs) {
        const OctreeAccess access(tree);
        Sampler sampler(access);
        double squared = 0.0;
        int n = 0;
        for (int i = 0; i < 60; ++i)
            for (int j = 0; j < 60; ++j) {
                const double s = (i + 0.5) / 60.0, t = (j + 0.5) / 60.0;
                const V3 point{x0 + s * (x1 - x0), y0 + t * (y1 - y0), 0.5};
                const double u = uvs[0][0] + s * (uvs[1][0] - uvs[0][0]);
                const double v = uvs[0][1] + t * (uvs[3][1] - uvs[0][1]);
                float want[4], got[3];
                map.sampleBilinear(u, v, WrapMode::ClampToEdge, WrapMode::ClampToEdge, want);
                EXPECT_TRUE(sampler.sample(point, Filter::Smooth, got).isOk());
                for (int c = 0; c < 3; ++c) {
                    const double e = 255.0 * (linearToSrgb(std::clamp(got[c], 0.0f, 1.0f)) - linearToSrgb(want[c]));
                    squared += e * e;
                    ++n;
                }
            }
        return 10.0 * std::log10(255.0 * 255.0 / (squared / n));
    };
    Result<Octree> one = bakeUvMaps(in);
    Result<Octree> many = bakeUvMaps(local);
    ASSERT_TRUE(one && many);
    EXPECT_EQ(many->maxDepth(), int(depths[2]));
    const double featureOne = psnr(*one, 0.45, 0.55, 0.86, 0.96, featureUv);
    const double featureLocal = psnr(*many, 0.45, 0.55, 0.86, 0.96, featureUv);
    const double bodyOne = psnr(*one, 0.1, 0.9, 0.1, 0.7, bodyUv);
    const double bodyLocal = psnr(*many, 0.1, 0.9, 0.1, 0.7, bodyUv);
    std::printf("feature: %.2f dB at one depth (%d), %.2f dB local (to %d); body %.2f -> %.2f dB; leaves %zu -> %zu\n",
                featureOne, one->maxDepth(), featureLocal, many->maxDepth(), bodyOne, bodyLocal, one->leafCount(),
                many->leafCount());
    EXPECT_GT(featureLocal, featureOne + 6.0);
    EXPECT_NEAR(bodyLocal, bodyOne, 0.05);  // the body is baked as before
    // The cost: the feature's leaves, about its area in cells of its depth.
    const double featureCells = 0.01 / std::pow(many->root().cellEdge(many->maxDepth()), 2);
    EXPECT_LT(double(many->leafCount() - one->leafCount()), 1.5 * featureCells);
    // The estimate made before baking follows the local depths.
    EXPECT_NEAR(estimateLeaves(local) / double(many->leafCount()), 1.0, 0.2);
}

}  // namespace
}  // namespace octex
