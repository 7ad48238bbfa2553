// The in-memory octree: cell addressing, building, depth-first iteration and location.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "octex/octree.h"

namespace octex {
namespace {

ChannelLayout rgb8() { return ChannelLayout{}; }

LeafSample leaf(int depth, uint32_t i, uint32_t j, uint32_t k, uint8_t r, uint8_t flags = 0) {
    LeafSample s;
    s.cell = {depth, i, j, k};
    s.value = {r, uint8_t(r + 1), uint8_t(r + 2)};
    s.normalFlags = flags;
    return s;
}

// A random set of up to `count` cells none of which contains another, at depths 1..maxDepth.
std::vector<LeafSample> randomLeaves(std::mt19937& rng, int maxDepth, size_t count) {
    std::vector<LeafSample> out;
    std::uniform_int_distribution<int> depthDist(1, maxDepth);
    for (size_t attempt = 0; attempt < 20 * count && out.size() < count; ++attempt) {
        const int d = depthDist(rng);
        std::uniform_int_distribution<uint32_t> coord(0, (1u << d) - 1);
        CellCoord c{d, coord(rng), coord(rng), coord(rng)};
        bool clash = false;
        for (const LeafSample& s : out) clash = clash || contains(c, s.cell) || contains(s.cell, c);
        if (clash) continue;
        out.push_back(leaf(d, c.i, c.j, c.k, uint8_t(rng()), uint8_t(1u << (rng() % 6))));
    }
    return out;
}

TEST(Cell, MortonRoundTripsAndInterleaves) {
    EXPECT_EQ(mortonEncode(1, 0, 0), 1u);
    EXPECT_EQ(mortonEncode(0, 1, 0), 2u);
    EXPECT_EQ(mortonEncode(0, 0, 1), 4u);
    EXPECT_EQ(mortonEncode(2, 0, 0), 8u);
    std::mt19937 rng(1);
    for (int n = 0; n < 1000; ++n) {
        const uint32_t i = rng() & 0x1fffff, j = rng() & 0x1fffff, k = rng() & 0x1fffff;
        uint32_t a, b, c;
        mortonDecode(mortonEncode(i, j, k), a, b, c);
        EXPECT_EQ(std::make_tuple(a, b, c), std::make_tuple(i, j, k));
        const CellCoord cell{kMaxDepth, i & 0xfffff, j & 0xfffff, k & 0xfffff};
        EXPECT_EQ(cellFromKey(cellKey(cell)), cell);
    }
}

TEST(Cell, ChildParentAndOrder) {
    const CellCoord c{3, 5, 2, 7};
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(c.child(i).parent(), c);
        EXPECT_EQ(c.child(i).childIndex(), i);
        EXPECT_TRUE(contains(c, c.child(i)));
        EXPECT_TRUE(depthFirstLess(c, c.child(i)));
        if (i > 0) {
            EXPECT_TRUE(depthFirstLess(c.child(i - 1), c.child(i)));
            EXPECT_TRUE(depthFirstLess(c.child(i - 1).child(7), c.child(i)));
        }
    }
    EXPECT_FALSE(contains(c.child(0), c));
}

TEST(RootCube, AroundCentresAndKeepsOneFinestCellOfMargin) {
    const int depth = 8;
    const RootCube cube = RootCube::around({-1, 0, 2}, {3, 1, 3}, depth);
    const double cell = cube.cellEdge(depth);
    EXPECT_NEAR(cube.edge, 4.0 + 2 * cell, 1e-12);
    EXPECT_NEAR(cube.origin[0], -1.0 - cell, 1e-12);
    EXPECT_NEAR(cube.origin[1] + cube.edge / 2, 0.5, 1e-12);
    EXPECT_NEAR(cube.origin[2] + cube.edge / 2, 2.5, 1e-12);
    const RootCube point = RootCube::around({1, 1, 1}, {1, 1, 1}, depth);
    EXPECT_GT(point.edge, 0.0);
}

TEST(RootCube, CellAtFindsTheCellHoldingAPoint) {
    RootCube cube;
    cube.origin = {10, 20, 30};
    cube.edge = 2;
    auto c = cube.cellAt({10.26, 21.0, 31.99}, 3);
    ASSERT_TRUE(c);
    EXPECT_EQ(*c, (CellCoord{3, 1, 4, 7}));
    EXPECT_EQ(*cube.cellAt({12, 22, 32}, 20), (CellCoord{20, (1u << 20) - 1, (1u << 20) - 1, (1u << 20) - 1}));
    EXPECT_FALSE(cube.cellAt({9.99, 21, 31}, 3));
    EXPECT_FALSE(cube.cellAt({std::nan(""), 21, 31}, 3));
    // Deep cells are resolved in double precision: the centre of any depth-20 cell maps back to it.
    std::mt19937 rng(3);
    for (int n = 0; n < 1000; ++n) {
        const CellCoord cell{20, uint32_t(rng() & 0xfffff), uint32_t(rng() & 0xfffff), uint32_t(rng() & 0xfffff)};
        EXPECT_EQ(*cube.cellAt(cube.cellCenter(cell), 20), cell);
    }
}

TEST(NormalFlags, DominantAxisDirection) {
    EXPECT_EQ(normalFlagFor({0.1, 0.9, -0.2}), kNormalPosY);
    EXPECT_EQ(normalFlagFor({0.1, 0.2, -0.9}), kNormalNegZ);
    EXPECT_EQ(normalFlagFor({-1, 0, 0}), kNormalNegX);
    EXPECT_EQ(normalFlagFor({0, 0, 0}), 0);
    EXPECT_EQ(normalFlagFor({std::nan(""), 1, 0}), 0);
}

TEST(Octree, EmptyTreeHasOnlyTheRoot) {
    auto t = buildOctree(rgb8(), RootCube{}, 5, {});
    ASSERT_TRUE(t) << t.status().message();
    EXPECT_EQ(t->nodeCount(), 1u);
    EXPECT_EQ(t->leafCount(), 0u);
    EXPECT_EQ(t->locate(CellCoord{3, 1, 1, 1}).kind, Octree::Location::Kind::Empty);
}

TEST(Octree, BuildHoldsExactlyTheSamplesInDepthFirstOrder) {
    std::mt19937 rng(7);
    for (int round = 0; round < 20; ++round) {
        const int maxDepth = 1 + round % 6;
        auto samples = randomLeaves(rng, maxDepth, 1 + rng() % 200);
        auto built = buildOctree(rgb8(), RootCube{}, maxDepth, samples);
        ASSERT_TRUE(built) << built.status().message();
        const Octree& t = *built;
        EXPECT_EQ(t.leafCount(), samples.size());

        std::sort(samples.begin(), samples.end(),
                  [](const LeafSample& a, const LeafSample& b) { return depthFirstLess(a.cell, b.cell); });
        struct Collect {
            std::vector<CellCoord> cells;
            std::vector<std::array<uint8_t, 3>> values;
            std::vector<CellCoord> nodes;
            void node(Octree::NodeIndex, const CellCoord& c) { nodes.push_back(c); }
            void leaf(Octree::NodeIndex, int, const CellCoord& c, const uint8_t* v) {
                cells.push_back(c);
                values.push_back({v[0], v[1], v[2]});
            }
        } got;
        t.visitDepthFirst(got);
        ASSERT_EQ(got.cells.size(), samples.size());
        for (size_t n = 0; n < samples.size(); ++n) {
            EXPECT_EQ(got.cells[n], samples[n].cell);
            EXPECT_EQ(got.values[n][0], samples[n].value[0]);
            EXPECT_EQ(got.values[n][2], samples[n].value[2]);
        }
        // Every node is an ancestor of some leaf, and nodes come before their descendants.
        EXPECT_EQ(got.nodes.size(), t.nodeCount());
        EXPECT_TRUE(std::is_sorted(got.nodes.begin(), got.nodes.end(), depthFirstLess));
    }
}

TEST(Octree, NormalFlagsAreOredUpToEveryAncestor) {
    auto t = buildOctree(rgb8(), RootCube{}, 3,
                         {leaf(3, 0, 0, 0, 1, kNormalPosX), leaf(3, 1, 0, 0, 2, kNormalNegZ),
                          leaf(2, 3, 3, 3, 3, kNormalPosY)});
    ASSERT_TRUE(t);
    EXPECT_EQ(t->normalFlags(Octree::kRoot), kNormalPosX | kNormalNegZ | kNormalPosY);
    const auto at = t->locate(CellCoord{2, 0, 0, 0});
    ASSERT_EQ(at.kind, Octree::Location::Kind::Node);
    EXPECT_EQ(t->normalFlags(at.node), kNormalPosX | kNormalNegZ);
}

TEST(Octree, LocateFindsLeavesNodesAndEmptyCells) {
    auto t = buildOctree(rgb8(), RootCube{}, 4, {leaf(4, 5, 6, 7, 10), leaf(2, 3, 0, 0, 20)});
    ASSERT_TRUE(t);
    using K = Octree::Location::Kind;
    auto a = t->locate(CellCoord{4, 5, 6, 7});
    ASSERT_EQ(a.kind, K::Leaf);
    EXPECT_EQ(t->leafValue(a.node, a.child)[0], 10);
    // A deeper query inside a shallower leaf stops at that leaf.
    auto b = t->locate(CellCoord{4, 13, 1, 2});
    ASSERT_EQ(b.kind, K::Leaf);
    EXPECT_EQ(b.cell, (CellCoord{2, 3, 0, 0}));
    EXPECT_EQ(t->leafValue(b.node, b.child)[0], 20);
    auto c = t->locate(CellCoord{3, 2, 3, 3});
    EXPECT_EQ(c.kind, K::Node);
    auto d = t->locate(CellCoord{4, 0, 15, 0});
    EXPECT_EQ(d.kind, K::Empty);
    EXPECT_EQ(d.cell.depth, 1);
    // By point: the centre of cell (4, 5, 6, 7).
    const RootCube cube;
    auto e = t->locate(cube.cellCenter(CellCoord{4, 5, 6, 7}), 4);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->kind, K::Leaf);
    EXPECT_FALSE(t->locate({2.0, 0.5, 0.5}, 4));
}

TEST(Octree, BuildRejectsDuplicatesNestingAndBadCells) {
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 3, {leaf(2, 1, 1, 1, 0), leaf(2, 1, 1, 1, 5)}).status().code(),
              Errc::InvalidArgument);
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 3, {leaf(3, 2, 2, 2, 0), leaf(2, 1, 1, 1, 5)}).status().code(),
              Errc::InvalidArgument);
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 3, {leaf(4, 0, 0, 0, 0)}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 3, {leaf(2, 4, 0, 0, 0)}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 3, {leaf(0, 0, 0, 0, 0)}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 21, {}).status().code(), Errc::InvalidArgument);
}

TEST(Octree, MemoryLimitIsEnforced) {
    std::mt19937 rng(9);
    auto samples = randomLeaves(rng, 6, 300);
    OctreeLimits limits;
    limits.maxMemoryBytes = 200;
    EXPECT_EQ(buildOctree(rgb8(), RootCube{}, 6, samples, limits).status().code(), Errc::LimitExceeded);
}

TEST(Octree, StatsCountPerDepthAndBytes) {
    auto t = buildOctree(rgb8(), RootCube{}, 3, {leaf(3, 0, 0, 0, 1), leaf(3, 1, 0, 0, 2), leaf(1, 1, 1, 1, 3)});
    ASSERT_TRUE(t);
    const OctreeStats s = t->stats();
    EXPECT_EQ(s.nodes, 3u);  // root, (1,0,0,0), (2,0,0,0)
    EXPECT_EQ(s.leaves, 3u);
    EXPECT_EQ(s.nodesPerDepth[0], 1u);
    EXPECT_EQ(s.nodesPerDepth[1], 1u);
    EXPECT_EQ(s.nodesPerDepth[2], 1u);
    EXPECT_EQ(s.leavesPerDepth[1], 1u);
    EXPECT_EQ(s.leavesPerDepth[3], 2u);
    EXPECT_EQ(s.deepestLeaf, 3);
    EXPECT_EQ(s.memoryBytes, 3u * 11u + 3u * 3u);
}

TEST(Octree, AssemblerRejectsInconsistentRecords) {
    const uint8_t v[8 * 16] = {};
    {
        OctreeAssembler a(rgb8(), RootCube{}, 3);
        EXPECT_EQ(a.addNode(0x01, 0x02, 0, nullptr, nullptr, v).code(), Errc::InvalidData);
    }
    {
        OctreeAssembler a(rgb8(), RootCube{}, 1);
        EXPECT_EQ(a.addNode(0x01, 0x00, 0, nullptr, nullptr, v).code(), Errc::Ok);
        EXPECT_EQ(a.addNode(0x01, 0x01, 0, nullptr, nullptr, v).code(), Errc::InvalidData);  // too deep
    }
    {
        OctreeAssembler a(rgb8(), RootCube{}, 3);
        EXPECT_TRUE(a.addNode(0x03, 0x01, 0, nullptr, nullptr, v));
        EXPECT_EQ(a.addNode(0x00, 0x00, 0, nullptr, nullptr, v).code(), Errc::InvalidData);  // childless
    }
    {
        // A chain of last-children: the depth of each record is still counted right.
        OctreeAssembler a(rgb8(), RootCube{}, 3);
        EXPECT_TRUE(a.addNode(0x81, 0x01, 0, nullptr, nullptr, v));
        EXPECT_EQ(a.nextDepth(), 1);
        EXPECT_TRUE(a.addNode(0x80, 0x00, 0, nullptr, nullptr, v));
        EXPECT_EQ(a.nextDepth(), 2);
        EXPECT_TRUE(a.addNode(0x80, 0x00, 0, nullptr, nullptr, v));
        EXPECT_EQ(a.nextDepth(), 3);
        EXPECT_EQ(a.addNode(0x80, 0x80, 0, nullptr, nullptr, v).code(), Errc::InvalidData);  // below depth 3
    }
    {
        OctreeAssembler a(rgb8(), RootCube{}, 3);
        EXPECT_TRUE(a.addNode(0x01, 0x01, 0, nullptr, nullptr, v));
        EXPECT_TRUE(a.complete());
        EXPECT_EQ(a.addNode(0x01, 0x01, 0, nullptr, nullptr, v).code(), Errc::InvalidData);
    }
    {
        OctreeAssembler a(rgb8(), RootCube{}, 3);
        EXPECT_TRUE(a.addNode(0x01, 0x00, 0, nullptr, nullptr, v));
        EXPECT_FALSE(std::move(a).finish());
    }
}

TEST(Octree, HeldAndMipValuesAreKeptApart) {
    const uint8_t held[3] = {7, 8, 9}, mip[3] = {1, 2, 3}, leaves[3] = {4, 5, 6};
    OctreeAssembler a(rgb8(), RootCube{}, 2);
    ASSERT_TRUE(a.addNode(0x03, 0x01, 0, nullptr, mip, leaves));
    ASSERT_TRUE(a.addNode(0x01, 0x01, kNormalPosZ, held, nullptr, leaves));
    auto t = std::move(a).finish();
    ASSERT_TRUE(t);
    EXPECT_FALSE(t->hasHeldValue(0));
    EXPECT_EQ(t->mipValue(0)[2], 3);
    const auto child = t->childNode(0, 1);
    EXPECT_EQ(t->heldValue(child)[0], 7);
    EXPECT_EQ(t->mipValue(child), nullptr);
    EXPECT_EQ(t->normalFlags(child), kNormalPosZ);
    EXPECT_EQ(t->stats().heldValues, 1u);
    EXPECT_EQ(t->stats().mipValues, 1u);
}

}  // namespace
}  // namespace octex
