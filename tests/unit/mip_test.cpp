// Mip values and normal flags (mip.h): orNormalFlagsUp leaves a built tree as
// it is, makes every node's flags the OR of what lies below it in a tree whose
// flags are wrong (as a file may hold them), is idempotent and changes no
// value; computeMipValues keeps the mip values already present; an infinite
// bleed tolerance makes every node with a mip value valid for minification.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "octex/mip.h"
#include "octex/octree.h"
#include "octex/tree_edit.h"

namespace octex {
namespace {

const ChannelLayout kRgb8{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};

Octree valueOf(Result<Octree> r) {
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return std::move(r).value();
}

// Random leaves at depths minLeafDepth..maxDepth (some cells empty), and a held
// value on every third node. The nodes above minLeafDepth have no leaf
// children. A leaf faces +X, +Y or +Z by the octant of the root it is in, and
// sometimes also by its octant at depth 2, so that no node's OR holds a −
// direction or saturates: a wrong flag shows.
Octree randomTree(uint32_t seed, int minLeafDepth = 1, int maxDepth = 5) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<LeafSample> leaves;
    std::vector<CellCoord> stack{CellCoord{}};
    while (!stack.empty()) {
        const CellCoord cell = stack.back();
        stack.pop_back();
        if (cell.depth < minLeafDepth || (cell.depth < maxDepth && u(rng) < 0.5f)) {
            for (int c = 0; c < 8; ++c) stack.push_back(cell.child(c));
        } else if (u(rng) >= 0.2f) {
            LeafSample s;
            s.cell = cell;
            for (int ch = 0; ch < 3; ++ch) s.value[size_t(ch)] = uint8_t(rng());
            const uint8_t first = uint8_t(1u << 2 * (cell.ancestor(1).childIndex() % 3));
            const uint8_t second = cell.depth >= 2 ? uint8_t(1u << 2 * (cell.ancestor(2).childIndex() % 3)) : first;
            s.normalFlags = u(rng) < 0.3f ? uint8_t(first | second) : first;
            leaves.push_back(s);
        }
    }
    Octree t = valueOf(buildOctree(kRgb8, RootCube{}, maxDepth, leaves));
    for (Octree::NodeIndex n = 0; n < t.nodeCount(); n += 3) {
        const uint8_t held[3] = {uint8_t(rng()), uint8_t(rng()), uint8_t(rng())};
        t.setHeldValue(n, held);
    }
    return t;
}

// The property: every node's flags are the OR of its interior children's and,
// when it has a leaf child, of `own[n]` (the flags it carried for its leaves).
void expectOredUp(const Octree& t, const std::vector<uint8_t>& own) {
    for (Octree::NodeIndex n = 0; n < t.nodeCount(); ++n) {
        uint8_t want = t.leafMask(n) ? own[n] : uint8_t(0);
        for (int c = 0; c < 8; ++c)
            if (t.interiorMask(n) >> c & 1u) want |= t.normalFlags(t.childNode(n, c));
        EXPECT_EQ(int(t.normalFlags(n)), int(want)) << "node " << n;
    }
}

std::vector<uint8_t> flagsOf(const Octree& t) {
    std::vector<uint8_t> out(t.nodeCount());
    for (Octree::NodeIndex n = 0; n < t.nodeCount(); ++n) out[n] = t.normalFlags(n);
    return out;
}

TEST(NormalFlags, BuiltTreeIsLeftAsItIs) {
    for (uint32_t seed = 1; seed <= 8; ++seed) {
        Octree t = randomTree(seed, 1 + int(seed % 3));
        computeMipValues(t);
        const Octree before = t;
        EXPECT_EQ(orNormalFlagsUp(t), 0u) << seed;
        EXPECT_EQ(t, before) << seed;
        expectOredUp(t, flagsOf(before));
    }
}

TEST(NormalFlags, WrongFlagsAreFixed) {
    for (uint32_t seed = 1; seed <= 8; ++seed) {
        Octree t = randomTree(seed, 1 + int(seed % 3));
        computeMipValues(t);
        std::mt19937 rng(seed + 100);
        for (Octree::NodeIndex n = 0; n < t.nodeCount(); ++n) t.setNormalFlags(n, uint8_t(rng() & kNormalAll));
        const Octree wrong = t;
        const std::vector<uint8_t> own = flagsOf(wrong);

        const size_t changed = orNormalFlagsUp(t);
        EXPECT_GT(changed, 0u) << seed;
        expectOredUp(t, own);

        // What buildOctree gives the tree's leaves, each carrying its parent's
        // flags; the node values carried over as they were.
        NodeValues values = collectNodeValues(wrong);
        values.normalFlags.clear();
        const Octree rebuilt =
            valueOf(rebuildOctree(wrong.layout(), wrong.root(), wrong.maxDepth(), collectLeaves(wrong), values));
        EXPECT_EQ(t, rebuilt) << seed;

        // The changed count, no flag lost where leaves are, no value changed.
        size_t differ = 0;
        for (Octree::NodeIndex n = 0; n < t.nodeCount(); ++n) {
            differ += t.normalFlags(n) != own[n];
            if (t.leafMask(n)) {
                EXPECT_EQ(t.normalFlags(n) & own[n], own[n]) << "node " << n;
            }
            EXPECT_EQ(t.hasHeldValue(n), wrong.hasHeldValue(n));
            EXPECT_EQ(t.hasMipValue(n), wrong.hasMipValue(n));
        }
        EXPECT_EQ(changed, differ) << seed;
        Octree same = t;
        for (Octree::NodeIndex n = 0; n < t.nodeCount(); ++n) same.setNormalFlags(n, own[n]);
        EXPECT_EQ(same, wrong) << seed;

        // A second pass changes nothing.
        const Octree once = t;
        EXPECT_EQ(orNormalFlagsUp(t), 0u) << seed;
        EXPECT_EQ(t, once) << seed;
    }
}

// By hand: root → (1,0,0,0) → (2,0,0,0), which has the only leaves.
TEST(NormalFlags, DeepestFlagsReachTheRootAndExtraFlagsAboveGo) {
    std::vector<LeafSample> leaves(2);
    leaves[0].cell = {3, 0, 0, 0};
    leaves[1].cell = {3, 1, 0, 0};
    Octree t = valueOf(buildOctree(kRgb8, RootCube{}, 3, leaves));
    ASSERT_EQ(t.nodeCount(), 3u);
    t.setNormalFlags(0, kNormalNegY | kNormalPosX);  // the root: no leaf child, no surface facing −Y
    t.setNormalFlags(1, 0);                          // (1,0,0,0): lost its flags
    t.setNormalFlags(2, kNormalPosZ);                // (2,0,0,0): its leaves face +Z
    EXPECT_EQ(orNormalFlagsUp(t), 2u);
    EXPECT_EQ(int(t.normalFlags(2)), int(kNormalPosZ));
    EXPECT_EQ(int(t.normalFlags(1)), int(kNormalPosZ));
    EXPECT_EQ(int(t.normalFlags(0)), int(kNormalPosZ));
}

// A node with leaf children and interior children: its own flags stay (they
// are its leaves'), its interior children's are added.
TEST(NormalFlags, ANodeWithLeavesKeepsItsFlagsAndGainsItsChildrens) {
    std::vector<LeafSample> leaves(2);
    leaves[0].cell = {1, 0, 0, 0};  // a leaf child of the root
    leaves[1].cell = {2, 2, 2, 2};  // below the root's interior child 7
    Octree t = valueOf(buildOctree(kRgb8, RootCube{}, 2, leaves));
    ASSERT_EQ(t.nodeCount(), 2u);
    t.setNormalFlags(0, kNormalNegX);
    t.setNormalFlags(1, kNormalPosY);
    EXPECT_EQ(orNormalFlagsUp(t), 1u);
    EXPECT_EQ(int(t.normalFlags(0)), int(kNormalNegX | kNormalPosY));
    EXPECT_EQ(int(t.normalFlags(1)), int(kNormalPosY));
}

TEST(NormalFlags, EmptyTree) {
    Octree t(kRgb8, RootCube{}, 4);
    t.setNormalFlags(0, kNormalAll);  // no surface at all
    EXPECT_EQ(orNormalFlagsUp(t), 1u);
    EXPECT_EQ(t.normalFlags(0), 0u);
}

TEST(MipValues, ValuesPresentAreKept) {
    Octree t = randomTree(7);
    const uint8_t kept[3] = {1, 2, 3};
    t.setMipValue(1, kept);
    EXPECT_EQ(computeMipValues(t), t.nodeCount() - 1);
    EXPECT_EQ(t.stats().mipValues, t.nodeCount());
    EXPECT_EQ(t.mipValue(1)[0], 1u);
    EXPECT_EQ(t.mipValue(1)[2], 3u);
    const Octree once = t;
    EXPECT_EQ(computeMipValues(t), 0u);
    EXPECT_EQ(t, once);
    // The last node has no interior child (children are numbered after their
    // parent): its mip value is the average of its leaves.
    const Octree::NodeIndex last = Octree::NodeIndex(t.nodeCount() - 1);
    ASSERT_GT(last, 1u);
    const std::vector<uint8_t> averages = nodeAverages(t);
    for (size_t ch = 0; ch < 3; ++ch) EXPECT_EQ(t.mipValue(last)[ch], averages[last * 3 + ch]);
}

// An infinite tolerance switches the rule off (mip.h): every node with a mip
// value is valid, one whose mip value is NaN (a NaN leaf averaged in) included.
TEST(Minifiability, AnInfiniteToleranceMakesEveryNodeWithAMipValueValid) {
    const ChannelLayout f32{1, SampleType::F32, ColorSpace::Data, Role::Other, false};
    OctreeAssembler a(f32, RootCube{}, 2);
    const float leaves[4] = {0.0f, std::nanf(""), 1.0f, 0.5f};
    ASSERT_TRUE(a.addNode(0x0f, 0x0f, uint8_t(kNormalPosX | kNormalNegX), nullptr, nullptr,
                          reinterpret_cast<const uint8_t*>(leaves)));
    Octree tree = std::move(a).finish().value();
    EXPECT_EQ(minifiableNodes(tree, std::numeric_limits<double>::infinity()).invalid, 1u);  // no mip value
    computeMipValues(tree);
    EXPECT_EQ(minifiableNodes(tree, 1.0).invalid, 1u);
    const Minifiability off = minifiableNodes(tree, std::numeric_limits<double>::infinity());
    EXPECT_EQ(off.invalid, 0u);
    EXPECT_TRUE(off.valid[0]);
}

}  // namespace
}  // namespace octex
