// The filtered look-up (lookup.h, Minification; paper §3.5): width 0 is the
// point look-up bit for bit, a footprint of a power-of-two number of cells is
// the surface-weighted box average of the aligned cube holding the point, other
// widths blend the two nearest levels continuously, nodes whose flags hold both
// directions of an axis are passed (no bleeding between the sides of a thin
// sheet), and a wide look-up from a .octr loads no deep tile.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/octr_file.h"
#include "octex/procedural.h"
#include "octex/tree_edit.h"

namespace octex {
namespace {

const ChannelLayout kSrgb8{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};
constexpr int kDepth = 7;

// A tilted sheet z = 0.45 + 0.1·x through the unit cube, one leaf per cell it
// crosses, random colours, every flag +Z (so every node is valid). Leaves where
// x < 0.25 are at depth 5 rather than 7: coarser than some footprints.
Octree tiltedSheet(uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<LeafSample> leaves;
    for (int depth : {5, kDepth}) {
        const uint32_t n = 1u << depth;
        const double edge = 1.0 / n;
        for (uint32_t i = 0; i < n; ++i) {
            const double x = (i + 0.5) * edge;
            if ((x < 0.25) != (depth == 5)) continue;
            for (uint32_t j = 0; j < n; ++j) {
                const uint32_t k = uint32_t((0.45 + 0.1 * x) / edge);
                LeafSample s;
                s.cell = {depth, i, j, k};
                for (int c = 0; c < 3; ++c) s.value[size_t(c)] = uint8_t(rng());
                s.normalFlags = kNormalPosZ;
                leaves.push_back(s);
            }
        }
    }
    Octree tree = buildOctree(kSrgb8, RootCube{{0, 0, 0}, 1.0}, kDepth, std::move(leaves)).value();
    computeMipValues(tree);
    return tree;
}

// The centre of every leaf of `tree`: points on its surface.
std::vector<std::array<double, 3>> leafCentres(const Octree& tree) {
    std::vector<std::array<double, 3>> points;
    for (const LeafSample& s : collectLeaves(tree)) points.push_back(tree.root().cellCenter(s.cell));
    return points;
}

// The surface-weighted average (a leaf at depth d weighs 4^(maxDepth - d)) of
// the leaves inside `cube`, in linear light, then in the stored encoding
// scaled to [0,1]: the box filter over that cube, computed from the leaves.
std::array<float, 3> boxAverage(const Octree& tree, const std::vector<LeafSample>& leaves, const CellCoord& cube) {
    double sum[3] = {0, 0, 0}, total = 0;
    for (const LeafSample& s : leaves) {
        if (!contains(cube, s.cell)) continue;
        const double w = std::ldexp(1.0, 2 * (tree.maxDepth() - s.cell.depth));
        float linear[3];
        decodeValue(tree.layout(), s.value.data(), linear);
        for (int c = 0; c < 3; ++c) sum[c] += w * linear[c];
        total += w;
    }
    std::array<float, 3> out{};
    for (int c = 0; c < 3; ++c) out[size_t(c)] = float(sum[c] / total);
    toStoredSpace(tree.layout(), out.data());
    return out;
}

TEST(FilteredLookUp, WidthZeroAndFootprintsBelowTheFinestCellAreThePointLookUpBitForBit) {
    const Octree tree = tiltedSheet(1);
    const OctreeAccess access(tree);
    Sampler point(access), filtered(access);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> any(-0.05, 1.05);
    const double finest = tree.root().cellEdge(kDepth);
    for (Filter f : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        for (int n = 0; n < 3000; ++n) {
            const std::array<double, 3> p{any(rng), any(rng), 0.45 + 0.1 * any(rng) + (any(rng) - 0.5) * 0.02};
            float a[3], b[3], c[3];
            ASSERT_TRUE(point.sample(p, f, a));
            ASSERT_TRUE(filtered.sample(p, 0.0, f, b));
            ASSERT_TRUE(filtered.sample(p, finest * 0.999, f, c));
            for (int ch = 0; ch < 3; ++ch) {
                if (std::isnan(a[ch])) {
                    EXPECT_TRUE(std::isnan(b[ch]) && std::isnan(c[ch]));
                    continue;
                }
                EXPECT_EQ(a[ch], b[ch]) << toString(f);
                EXPECT_EQ(a[ch], c[ch]) << toString(f);
            }
        }
    }
}

TEST(FilteredLookUp, APowerOfTwoFootprintIsTheSurfaceWeightedAverageOfTheAlignedCube) {
    // Tolerance: the mip value is that average rounded to the stored encoding
    // (half an 8-bit code value), decoded through float sRGB curves (~1e-6);
    // nothing else stands between them.
    constexpr float kTolerance = 0.5f / 255.0f + 1e-5f;
    const Octree tree = tiltedSheet(3);
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const double finest = tree.root().cellEdge(kDepth);
    const std::vector<LeafSample> leaves = collectLeaves(tree);
    size_t boxes = 0, coarser = 0;
    for (int cells : {2, 8, 32}) {
        const int level = kDepth - int(std::log2(cells));
        const auto points = leafCentres(tree);
        for (size_t n = 0; n < points.size(); n += 3) {
            const auto& p = points[n];
            float got[3];
            ASSERT_TRUE(sampler.sample(p, cells * finest, Filter::Smooth, got));
            const Octree::Location leaf = *tree.locate(p, kDepth);
            if (leaf.cell.depth <= level) {  // the texture is no finer than the footprint here
                float point[3];
                ASSERT_TRUE(sampler.sample(p, Filter::Smooth, point));
                for (int c = 0; c < 3; ++c) EXPECT_EQ(got[c], point[c]);
                ++coarser;
                continue;
            }
            toStoredSpace(tree.layout(), got);
            const std::array<float, 3> want = boxAverage(tree, leaves, leaf.cell.ancestor(level));
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[size_t(c)], kTolerance) << cells << " cells";
            ++boxes;
        }
    }
    EXPECT_GT(boxes, 10000u);
    EXPECT_GT(coarser, 50u);
}

TEST(FilteredLookUp, OtherWidthsBlendTheTwoNearestLevelsContinuously) {
    const Octree tree = tiltedSheet(4);
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const double finest = tree.root().cellEdge(kDepth);
    const auto points = leafCentres(tree);
    for (size_t n = 0; n < points.size(); n += 7) {
        const auto& p = points[n];
        float at4[3], at8[3], mid[3], below[3], above[3];
        ASSERT_TRUE(sampler.sample(p, 4 * finest, Filter::Smooth, at4));
        ASSERT_TRUE(sampler.sample(p, 8 * finest, Filter::Smooth, at8));
        // log2 of the width halfway between the two levels: equal weights.
        ASSERT_TRUE(sampler.sample(p, std::sqrt(32.0) * finest, Filter::Smooth, mid));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c], 0.5f * (at4[c] + at8[c]), 1e-6f);
        // No jump where the level changes: just below and above 8 cells.
        ASSERT_TRUE(sampler.sample(p, 8 * finest * (1 - 1e-7), Filter::Smooth, below));
        ASSERT_TRUE(sampler.sample(p, 8 * finest * (1 + 1e-7), Filter::Smooth, above));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(below[c], at8[c], 1e-5f);
            EXPECT_NEAR(above[c], at8[c], 1e-5f);
        }
    }
}

// Two parallel sheets filling the cube's x and y, a quarter of a finest cell
// apart: red facing +Z in z-cell k, blue facing −Z in z-cell k − 1 (both at
// the finest depth). With k odd the two cells share every ancestor.
Octree thinSheets(uint32_t k) {
    std::vector<LeafSample> leaves;
    const uint32_t n = 1u << kDepth;
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = 0; j < n; ++j) {
            LeafSample red, blue;
            red.cell = {kDepth, i, j, k};
            red.value = {255, 0, 0};
            red.normalFlags = kNormalPosZ;
            blue.cell = {kDepth, i, j, k - 1};
            blue.value = {0, 0, 255};
            blue.normalFlags = kNormalNegZ;
            leaves.push_back(red);
            leaves.push_back(blue);
        }
    Octree tree = buildOctree(kSrgb8, RootCube{{0, 0, 0}, 1.0}, kDepth, std::move(leaves)).value();
    computeMipValues(tree);
    return tree;
}

TEST(FilteredLookUp, NodesHoldingBothSidesOfAThinSheetArePassedSoNoColourBleeds) {
    const double finest = 1.0 / (1u << kDepth);
    for (uint32_t k : {65u, 64u}) {  // sharing every ancestor; apart at every depth >= 1
        const Octree tree = thinSheets(k);
        const OctreeAccess strict(tree), off(tree, std::numeric_limits<double>::infinity());
        Sampler withValidity(strict), withoutValidity(off);
        std::mt19937 rng(k);
        std::uniform_real_distribution<double> any(0.0, 1.0);
        double purple = 0;
        for (int n = 0; n < 500; ++n) {
            const std::array<double, 3> onRed{any(rng), any(rng), (k + 0.125) * finest};
            for (int cells : {1, 3, 8, 16, 64}) {
                float v[3];
                ASSERT_TRUE(withValidity.sample(onRed, cells * finest, Filter::Smooth, v));
                if (cells == 1) continue;  // the point look-up: the B-spline reaches the blue cell below
                EXPECT_EQ(v[0], 1.0f) << k << " " << cells;
                EXPECT_EQ(v[2], 0.0f) << k << " " << cells;
                ASSERT_TRUE(withoutValidity.sample(onRed, cells * finest, Filter::Smooth, v));
                if (k % 2 == 1) purple = std::max(purple, double(v[2]));
            }
        }
        // Sharing ancestors, the averages are purple: validity is what stops it.
        if (k % 2 == 1) {
            EXPECT_GT(purple, 0.2);
        }
    }
}

TEST(FilteredLookUp, LeavesWithinTheBleedToleranceOfTheAverageMayBeMinified) {
    // The rule of mip.h: opposing flags are forgiven where every leaf below is
    // within the tolerance of the node's mip value.
    const Minifiability distinct = minifiableNodes(thinSheets(65), kDefaultBleedTolerance);
    // The shared ancestors: every node at depths 0..kDepth - 1 holding z-cells 64 and 65.
    uint64_t shared = 0;
    for (int d = 0; d < kDepth; ++d) {
        EXPECT_EQ(distinct.invalidPerDepth[size_t(d)], uint64_t(1) << (2 * d));
        shared += uint64_t(1) << (2 * d);
    }
    EXPECT_EQ(distinct.invalid, shared);
    // Two sides of the same colour: nothing to bleed.
    std::vector<LeafSample> leaves = collectLeaves(thinSheets(65));
    for (LeafSample& s : leaves) s.value = {10, 200, 30};
    Octree same = buildOctree(kSrgb8, RootCube{{0, 0, 0}, 1.0}, kDepth, leaves).value();
    computeMipValues(same);
    EXPECT_EQ(minifiableNodes(same, 0.0).invalid, 0u);
    // One code value apart: invalid at tolerance 0, valid at one code value.
    for (LeafSample& s : leaves)
        if (s.cell.k == 65) s.value[1] = 201;
    Octree near = buildOctree(kSrgb8, RootCube{{0, 0, 0}, 1.0}, kDepth, leaves).value();
    computeMipValues(near);
    EXPECT_GT(minifiableNodes(near, 0.0).invalid, 0u);
    EXPECT_EQ(minifiableNodes(near, 1.0 / 255.0).invalid, 0u);
    // A tree without mip values minifies nowhere.
    const Octree bare = buildOctree(kSrgb8, RootCube{{0, 0, 0}, 1.0}, kDepth, leaves).value();
    EXPECT_EQ(minifiableNodes(bare, 1.0).invalid, bare.nodeCount());
}

TEST(FilteredLookUp, RefusesANegativeOrNanWidth) {
    const Octree tree = tiltedSheet(5);
    const OctreeAccess access(tree);
    Sampler sampler(access);
    float v[3];
    EXPECT_EQ(sampler.sample({0.5, 0.5, 0.5}, -1.0, Filter::Smooth, v).code(), Errc::InvalidArgument);
    EXPECT_EQ(sampler.sample({0.5, 0.5, 0.5}, std::nan(""), Filter::Smooth, v).code(), Errc::InvalidArgument);
    // Wider than the root: the root's average.
    ASSERT_TRUE(sampler.sample({0.5, 0.5, 0.5}, 10.0, Filter::Smooth, v));
    EXPECT_FALSE(std::isnan(v[0]));
}

TEST(FilteredLookUp, AWideLookUpFromARenderFileLoadsNoDeepTile) {
    Octree tree = makeSphereShellTexture(kDepth).value();
    computeMipValues(tree);
    MemoryOutputStream out;
    OctrWriteOptions options;
    options.tileDepth = 3;
    ASSERT_TRUE(writeOctr(out, tree, "{}", options));
    const std::vector<uint8_t> bytes = out.release();
    const double finest = tree.root().cellEdge(kDepth);
    std::mt19937 rng(6);
    std::normal_distribution<double> normal;
    size_t pointLoads = 0;
    for (int n = 0; n < 40; ++n) {
        std::array<double, 3> p{normal(rng), normal(rng), normal(rng)};
        const double r = 1.0 / std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& x : p) x *= r;
        // A footprint of a depth-2 cell reads depths 0..2 (and 3 when blending): tile 0 only.
        auto wide = OctrFile::fromBytes(bytes, "t.octr");
        ASSERT_TRUE(wide);
        Sampler sampler(**wide);
        float v[3];
        ASSERT_TRUE(sampler.sample(p, 32 * finest, Filter::Smooth, v));
        ASSERT_FALSE(std::isnan(v[0]));
        EXPECT_EQ((*wide)->cacheStats().tilesLoaded, 0u);
        // The point look-up reads the leaves, inside the tiles.
        ASSERT_TRUE(sampler.sample(p, Filter::Smooth, v));
        pointLoads += (*wide)->cacheStats().tilesLoaded;
    }
    EXPECT_GT(pointLoads, 40u);
}

}  // namespace
}  // namespace octex
