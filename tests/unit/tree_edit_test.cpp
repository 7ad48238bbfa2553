// Tree editing (tree_edit.h): rebuild of a tree's own leaves and node values,
// filtering, the refinement rule, refining leaves without changing look-ups,
// merge precedence, merging disjoint pieces, and mismatched trees.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/octree.h"
#include "octex/tree_edit.h"

namespace octex {
namespace {

using V3 = std::array<double, 3>;

// Exact values, so that refining is checked without the layout's quantizing.
const ChannelLayout kLinear{3, SampleType::F32, ColorSpace::Linear, Role::Other, false};

LeafSample leafOf(const ChannelLayout& layout, const CellCoord& cell, const std::array<float, 3>& colour,
                  uint8_t flags = 0) {
    LeafSample s;
    s.cell = cell;
    encodeValue(layout, colour.data(), s.value.data());
    s.normalFlags = flags;
    return s;
}

Octree build(const ChannelLayout& layout, int maxDepth, const std::vector<LeafSample>& leaves) {
    Result<Octree> t = buildOctree(layout, RootCube{}, maxDepth, leaves);
    EXPECT_TRUE(t.isOk()) << t.status().message();
    return std::move(t).value();
}

Octree valueOf(Result<Octree> r) {
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return std::move(r).value();
}

// Every cell of `depth` a leaf with a random colour.
Octree fullTree(int depth, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const uint32_t n = 1u << depth;
    std::vector<LeafSample> leaves;
    for (uint32_t k = 0; k < n; ++k)
        for (uint32_t j = 0; j < n; ++j)
            for (uint32_t i = 0; i < n; ++i)
                leaves.push_back(leafOf(kLinear, {depth, i, j, k}, {u(rng), u(rng), u(rng)}));
    return build(kLinear, depth + 2, leaves);
}

// Random leaves at depths minLeafDepth..maxDepth (a share `emptyShare` of the
// cells empty), random normal flags, random held values on every
// `heldEvery`th node.
Octree mixedTree(uint32_t seed, int maxDepth = 4, float emptyShare = 0.15f, Octree::NodeIndex heldEvery = 3,
                 int minLeafDepth = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<LeafSample> leaves;
    std::vector<CellCoord> stack{CellCoord{}};
    while (!stack.empty()) {
        const CellCoord cell = stack.back();
        stack.pop_back();
        const float roll = u(rng);
        if (cell.depth < minLeafDepth || (cell.depth < maxDepth && roll < 0.45f)) {
            for (int c = 0; c < 8; ++c) stack.push_back(cell.child(c));
        } else if (u(rng) >= emptyShare) {
            leaves.push_back(leafOf(kLinear, cell, {u(rng), u(rng), u(rng)}, uint8_t(1u << (rng() % 6))));
        }
    }
    Octree t = build(kLinear, maxDepth, leaves);
    for (Octree::NodeIndex n = 0; n < t.nodeCount(); n += heldEvery) {
        const std::array<float, 3> held{u(rng), u(rng), u(rng)};
        uint8_t stored[16];
        encodeValue(kLinear, held.data(), stored);
        t.setHeldValue(n, stored);
    }
    return t;
}

std::vector<float> smooth(const Octree& t, const std::vector<V3>& points) {
    const OctreeAccess access(t);
    Sampler sampler(access);
    std::vector<float> out(points.size() * 3);
    for (size_t n = 0; n < points.size(); ++n)
        EXPECT_TRUE(sampler.sample(points[n], Filter::Smooth, &out[3 * n]).isOk());
    return out;
}

// A 5×5×5 grid of points strictly inside a cell.
std::vector<V3> pointsIn(const Octree& t, const CellCoord& cell) {
    const V3 lo = t.root().cellMin(cell);
    const double e = t.root().cellEdge(cell.depth);
    std::vector<V3> out;
    for (int z = 0; z < 5; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 5; ++x)
                out.push_back({lo[0] + e * (x + 0.5) / 5, lo[1] + e * (y + 0.5) / 5, lo[2] + e * (z + 0.5) / 5});
    return out;
}

void expectSameLookups(const Octree& before, const Octree& after, const std::vector<V3>& points) {
    const std::vector<float> a = smooth(before, points), b = smooth(after, points);
    for (size_t n = 0; n < a.size(); ++n) EXPECT_NEAR(a[n], b[n], 2e-6) << "point " << n / 3 << " channel " << n % 3;
}

std::array<float, 3> decoded(const ChannelLayout& layout, const uint8_t* v) {
    std::array<float, 3> out{};
    decodeValue(layout, v, out.data());
    return out;
}

TEST(TreeEdit, RebuildOfOwnLeavesAndNodeValuesIsEqual) {
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        Octree t = mixedTree(seed);
        computeMipValues(t);
        t.setNormalFlags(Octree::kRoot, kNormalPosX);  // not the OR of the leaves below: carried as it is
        const Octree r =
            valueOf(rebuildOctree(t.layout(), t.root(), t.maxDepth(), collectLeaves(t), collectNodeValues(t)));
        EXPECT_EQ(r, t) << seed;
    }
}

TEST(TreeEdit, RebuildDropsValuesOfCellsThatAreNotNodes) {
    const Octree t = fullTree(2, 3);
    NodeValues carried;
    StoredValue v{};
    carried.held[cellKey({2, 1, 1, 1})] = v;  // a leaf
    carried.mip[cellKey({3, 0, 0, 0})] = v;   // inside a leaf
    carried.held[cellKey({1, 0, 0, 0})] = v;  // a node
    carried.normalFlags[cellKey({2, 0, 0, 0})] = kNormalAll;
    const Octree r = valueOf(rebuildOctree(t.layout(), t.root(), t.maxDepth(), collectLeaves(t), carried));
    EXPECT_EQ(r.stats().heldValues, 1u);
    EXPECT_EQ(r.stats().mipValues, 0u);
    EXPECT_TRUE(r.hasHeldValue(r.locate(CellCoord{1, 0, 0, 0}).node));
    EXPECT_EQ(r.normalFlags(r.locate(CellCoord{2, 0, 0, 0}).node), t.normalFlags(t.locate(CellCoord{2, 0, 0, 0}).node));
}

TEST(TreeEdit, RebuildRefusesKeysThatAreNotCellKeys) {
    const Octree t = fullTree(1, 3);
    for (const uint64_t key : {uint64_t(0), uint64_t(2), uint64_t(1) << 63}) {
        NodeValues carried;
        carried.normalFlags[key] = kNormalPosX;
        EXPECT_EQ(rebuildOctree(t.layout(), t.root(), t.maxDepth(), collectLeaves(t), carried).status().code(),
                  Errc::InvalidArgument)
            << key;
    }
}

TEST(TreeEdit, FilterAlwaysTrueIsIdentity) {
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        Octree t = mixedTree(seed);
        computeMipValues(t);
        EXPECT_EQ(valueOf(filterOctree(t, [](const CellCoord&, const uint8_t*) { return true; })), t) << seed;
        const std::vector<LeafSample> leaves = collectLeaves(t);
        const std::vector<LeafSample> kept =
            filterLeaves(leaves, [](const CellCoord&, const uint8_t*) { return true; });
        ASSERT_EQ(kept.size(), leaves.size());
        for (size_t n = 0; n < kept.size(); ++n) {
            EXPECT_EQ(kept[n].cell, leaves[n].cell);
            EXPECT_EQ(kept[n].value, leaves[n].value);
        }
    }
}

TEST(TreeEdit, FilterKeepsWhatThePredicateAcceptsAndTheNodesAboveIt) {
    const Octree t = mixedTree(7);
    // Keep the half x < 0.5 (the cells with i's top bit clear).
    const auto lowX = [](const CellCoord& c, const uint8_t*) { return (c.i >> (c.depth - 1)) == 0; };
    const Octree f = valueOf(filterOctree(t, lowX));
    size_t expected = 0;
    for (const LeafSample& s : collectLeaves(t)) expected += lowX(s.cell, nullptr);
    EXPECT_EQ(f.leafCount(), expected);
    EXPECT_GT(f.leafCount(), 0u);
    EXPECT_LT(f.leafCount(), t.leafCount());
    for (const LeafSample& s : collectLeaves(f)) {
        EXPECT_TRUE(lowX(s.cell, nullptr));
        const Octree::Location loc = t.locate(s.cell);
        ASSERT_EQ(loc.kind, Octree::Location::Kind::Leaf);
        EXPECT_TRUE(std::equal(s.value.begin(), s.value.begin() + ptrdiff_t(t.bytesPerValue()),
                               t.leafValue(loc.node, loc.child)));
    }
    // Nodes that remain keep their held values and flags.
    struct Check {
        const Octree& t;
        const Octree& f;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            const Octree::NodeIndex m = t.locate(cell).node;
            EXPECT_EQ(f.normalFlags(n), t.normalFlags(m));
            ASSERT_EQ(f.hasHeldValue(n), t.hasHeldValue(m));
            if (f.hasHeldValue(n)) {
                EXPECT_TRUE(std::equal(f.heldValue(n), f.heldValue(n) + f.bytesPerValue(), t.heldValue(m)));
            }
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    f.visitDepthFirst(Check{t, f});
}

TEST(TreeEdit, VirtualChildWeighsThreeQuartersMainOneQuarterToward) {
    RefinementNeighbourhood around;
    around.channels = 3;
    uint8_t centre[16], east[16];
    const std::array<float, 3> c{0.2f, 0.4f, 0.6f}, e{1.0f, 0.0f, 0.5f};
    encodeValue(kLinear, c.data(), centre);
    encodeValue(kLinear, e.data(), east);
    around.set(kLinear, RefinementNeighbourhood::kCentre, centre);
    around.set(kLinear, RefinementNeighbourhood::slot(1, 0, 0), east);
    float out[3];
    virtualChild(around, 1, out);  // the +x child: 3/4 centre, 1/4 east (the others empty)
    for (int ch = 0; ch < 3; ++ch) EXPECT_FLOAT_EQ(out[ch], 0.75f * c[ch] + 0.25f * e[ch]);
    virtualChild(around, 0, out);  // the -x child reads only the centre
    for (int ch = 0; ch < 3; ++ch) EXPECT_FLOAT_EQ(out[ch], c[ch]);
    RefinementNeighbourhood empty;
    empty.channels = 3;
    virtualChild(empty, 0, out);
    EXPECT_TRUE(std::isnan(out[0]) && std::isnan(out[1]) && std::isnan(out[2]));
}

TEST(TreeEdit, RefineKeepsLookupsAndTheOldValueAsHeldValue) {
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        const Octree t = fullTree(3, seed);
        const CellCoord a{3, 3, 4, 2}, b{3, 4, 4, 2};  // inside, away from the cube's faces; neighbours
        const Octree r = valueOf(refineLeaves(t, {a}));
        const Octree::Location before = t.locate(a), after = r.locate(a);
        ASSERT_EQ(after.kind, Octree::Location::Kind::Node);
        EXPECT_EQ(r.childMask(after.node), 0xff);
        EXPECT_EQ(r.leafMask(after.node), 0xff);
        ASSERT_TRUE(r.hasHeldValue(after.node));
        EXPECT_TRUE(std::equal(r.heldValue(after.node), r.heldValue(after.node) + r.bytesPerValue(),
                               t.leafValue(before.node, before.child)));
        EXPECT_EQ(r.leafCount(), t.leafCount() + 7);
        expectSameLookups(t, r, pointsIn(t, a));
        // Beside a refined node (its held value its old value), and both at once.
        const Octree rb = valueOf(refineLeaves(r, {b}));
        expectSameLookups(t, rb, pointsIn(t, b));
        EXPECT_EQ(valueOf(refineLeaves(t, {b, a, b})), rb);
        // Refined again, one level further down.
        const Octree deeper = valueOf(refineLeaves(r, {a.child(5)}));
        expectSameLookups(t, deeper, pointsIn(t, a.child(5)));
    }
}

// Refining beside leaves of other depths: the cells around a refined leaf
// inside shallower leaves are the look-up's virtual cells. Every cell covered,
// every node with a held value, leaves at depths 3..5 and refined leaves away
// from the cube's faces (outside it is empty), so no coverage is partial.
TEST(TreeEdit, RefineKeepsLookupsAtAnyMixOfDepths) {
    for (uint32_t seed = 1; seed <= 6; ++seed) {
        const Octree t = mixedTree(seed, 5, 0.0f, 1, 3);
        std::vector<CellCoord> refinable;
        for (const LeafSample& s : collectLeaves(t)) {
            const CellCoord base = s.cell.ancestor(3);
            const bool inner = std::min({base.i, base.j, base.k}) >= 2 && std::max({base.i, base.j, base.k}) <= 5;
            if (inner && s.cell.depth < t.maxDepth()) refinable.push_back(s.cell);
        }
        ASSERT_FALSE(refinable.empty());
        std::mt19937 rng(seed);
        for (int pick = 0; pick < 6; ++pick) {
            const CellCoord cell = refinable[rng() % refinable.size()];
            const Octree r = valueOf(refineLeaves(t, {cell}));
            std::vector<V3> points = pointsIn(t, cell);
            for (int d = -1; d <= 1; d += 2)
                if (const auto beside = offsetCell(cell, d, 0, 0)) {
                    const std::vector<V3> more = pointsIn(t, *beside);
                    points.insert(points.end(), more.begin(), more.end());
                }
            expectSameLookups(t, r, points);
            // And once more inside, at a corner beside the cells around it.
            if (cell.depth + 1 == t.maxDepth()) continue;
            const Octree twice = valueOf(refineLeaves(r, {cell.child(7)}));
            expectSameLookups(t, twice, pointsIn(t, cell.child(7)));
        }
    }
}

TEST(TreeEdit, RefineRefusesWhatIsNotARefinableLeaf) {
    const Octree t = mixedTree(2);
    const Octree full = fullTree(2, 1);                                                             // max depth 4
    EXPECT_EQ(refineLeaves(full, {CellCoord{1, 0, 0, 0}}).status().code(), Errc::InvalidArgument);  // a node
    EXPECT_EQ(refineLeaves(full, {CellCoord{3, 0, 0, 0}}).status().code(), Errc::InvalidArgument);  // inside a leaf
    EXPECT_EQ(refineLeaves(full, {CellCoord{2, 4, 0, 0}}).status().code(), Errc::InvalidArgument);  // no cell
    EXPECT_EQ(refineLeaves(full, {CellCoord{-1, 0, 0, 0}}).status().code(), Errc::InvalidArgument);
    const Octree deep =
        valueOf(refineLeaves(valueOf(refineLeaves(full, {CellCoord{2, 1, 1, 1}})), {CellCoord{3, 2, 2, 2}}));
    EXPECT_EQ(refineLeaves(deep, {CellCoord{4, 4, 4, 4}}).status().code(), Errc::InvalidArgument);  // max depth
    std::vector<CellCoord> none;
    EXPECT_EQ(valueOf(refineLeaves(t, none)), t);
}

TEST(TreeEdit, MergePrecedence) {
    const ChannelLayout& L = kLinear;
    // under: depth-2 leaves in octant 0 and octant 7, colour per cell; a leaf at depth 1 in octant 1.
    std::vector<LeafSample> underLeaves;
    for (const CellCoord octant : {CellCoord{1, 0, 0, 0}, CellCoord{1, 1, 1, 1}})
        for (int c = 0; c < 8; ++c)
            underLeaves.push_back(leafOf(L, octant.child(c), {0.1f * float(c), 0.5f, 0.9f}, kNormalPosZ));
    underLeaves.push_back(leafOf(L, {1, 1, 0, 0}, {0.3f, 0.3f, 0.3f}, kNormalPosZ));
    Octree under = build(L, 4, underLeaves);
    computeMipValues(under);
    uint8_t grey[16], dark[16];
    encodeValue(L, std::array<float, 3>{0.7f, 0.7f, 0.7f}.data(), grey);
    encodeValue(L, std::array<float, 3>{0.2f, 0.2f, 0.2f}.data(), dark);
    under.setHeldValue(under.locate(CellCoord{1, 0, 0, 0}).node, grey);
    under.setHeldValue(under.locate(CellCoord{1, 1, 1, 1}).node, grey);  // under a leaf of over: dropped
    // over: the same cell as one of under's leaves, a depth-1 leaf over under's
    // octant 7, and a depth-3 leaf inside under's depth-1 leaf.
    const CellCoord same{2, 1, 0, 0}, coarse{1, 1, 1, 1}, fine{3, 5, 0, 0};
    Octree over = build(L, 4,
                        {leafOf(L, same, {1, 0, 0}, kNormalNegX), leafOf(L, coarse, {0, 1, 0}, kNormalNegX),
                         leafOf(L, fine, {0, 0, 1}, kNormalNegX)});
    over.setHeldValue(over.locate(CellCoord{1, 0, 0, 0}).node, dark);
    const Octree m = valueOf(mergeOctrees(under, over));

    const auto valueAt = [&](const Octree& t, const CellCoord& c) {
        const Octree::Location loc = t.locate(c);
        EXPECT_EQ(loc.kind, Octree::Location::Kind::Leaf);
        EXPECT_EQ(loc.cell, c);
        return decoded(L, t.leafValue(loc.node, loc.child));
    };
    EXPECT_EQ(valueAt(m, same), (std::array<float, 3>{1, 0, 0}));
    EXPECT_EQ(valueAt(m, coarse), (std::array<float, 3>{0, 1, 0}));  // under's leaves below it are gone
    EXPECT_EQ(valueAt(m, fine), (std::array<float, 3>{0, 0, 1}));
    for (int c = 0; c < 8; ++c) {
        const CellCoord piece = CellCoord{1, 0, 0, 0}.child(c);
        if (piece != same) {
            EXPECT_EQ(valueAt(m, piece), valueAt(under, piece));
        }
    }
    // under's depth-1 leaf became a node holding its old value; its pieces that
    // hold no leaf of over have the values refining gives them.
    const Octree::Location refinedNode = m.locate(CellCoord{1, 1, 0, 0});
    ASSERT_EQ(refinedNode.kind, Octree::Location::Kind::Node);
    EXPECT_EQ(decoded(L, m.heldValue(refinedNode.node)), (std::array<float, 3>{0.3f, 0.3f, 0.3f}));
    const Octree refinedOnce = valueOf(refineLeaves(under, {CellCoord{1, 1, 0, 0}}));
    const Octree refinedTwice = valueOf(refineLeaves(refinedOnce, {fine.parent()}));
    for (int c = 0; c < 8; ++c) {
        const CellCoord piece = CellCoord{1, 1, 0, 0}.child(c);
        if (piece != fine.parent()) {
            EXPECT_EQ(valueAt(m, piece), valueAt(refinedOnce, piece));
        }
        const CellCoord finer = fine.parent().child(c);
        if (finer != fine) {
            EXPECT_EQ(valueAt(m, finer), valueAt(refinedTwice, finer));
        }
    }
    // Held values: over's where both have one, the refined leaves' old values.
    EXPECT_EQ(decoded(L, m.heldValue(m.locate(CellCoord{1, 0, 0, 0}).node)), (std::array<float, 3>{0.2f, 0.2f, 0.2f}));
    EXPECT_EQ(m.stats().heldValues, 3u);
    // Flags of both trees, no mip values.
    EXPECT_EQ(m.normalFlags(Octree::kRoot), kNormalPosZ | kNormalNegX);
    EXPECT_EQ(m.stats().mipValues, 0u);
    EXPECT_EQ(m.leafCount(), 8u + 1u + 7u + 8u);
}

TEST(TreeEdit, MergeOfDisjointHalvesIsTheWhole) {
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        const Octree whole = mixedTree(seed);
        for (int axis = 0; axis < 3; ++axis) {
            const auto low = [axis](const CellCoord& c, const uint8_t*) {
                const uint32_t u = axis == 0 ? c.i : axis == 1 ? c.j : c.k;
                return (u >> (c.depth - 1)) == 0;
            };
            const Octree a = valueOf(filterOctree(whole, low));
            const Octree b =
                valueOf(filterOctree(whole, [&](const CellCoord& c, const uint8_t* v) { return !low(c, v); }));
            EXPECT_EQ(valueOf(mergeOctrees(a, b)), whole) << seed << " axis " << axis;
            EXPECT_EQ(valueOf(mergeOctrees(b, a)), whole) << seed << " axis " << axis;
        }
    }
}

TEST(TreeEdit, MergeOfMismatchedTreesIsAnError) {
    const Octree t = fullTree(2, 1);
    ChannelLayout rgba = kLinear;
    rgba.channels = 4;
    rgba.hasAlpha = true;
    const Octree otherLayout(rgba, t.root(), t.maxDepth());
    const Octree otherRoot(t.layout(), RootCube{{0.0, 0.0, 0.0}, 2.0}, t.maxDepth());
    const Octree otherDepth(t.layout(), t.root(), t.maxDepth() + 1);
    for (const Octree* other : {&otherLayout, &otherRoot, &otherDepth}) {
        EXPECT_EQ(mergeOctrees(t, *other).status().code(), Errc::InvalidArgument);
        EXPECT_EQ(mergeOctrees(*other, t).status().code(), Errc::InvalidArgument);
    }
    EXPECT_EQ(valueOf(mergeOctrees(t, Octree(t.layout(), t.root(), t.maxDepth()))), t);
}

}  // namespace
}  // namespace octex
