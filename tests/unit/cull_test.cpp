// Culling a tree to a surface (cull.h): against a brute-force reference of the
// rasterizer's rule (every leaf against every triangle), on rasterized and on
// generated trees of one and of several depths.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>
#include <limits>
#include <random>
#include <set>

#include "octex/cull.h"
#include "octex/mip.h"
#include "octex/rasterize.h"
#include "octex/tree_edit.h"
#include "octex/triangle_cells.h"

namespace octex {
namespace {

const RootCube kUnit{{0.0, 0.0, 0.0}, 1.0};

// Small random triangles in the unit cube, then a few that lie in cell
// boundary planes (where the half-open rule decides), a degenerate and a
// non-finite one.
std::vector<RasterTriangle> randomMesh(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> u(0.05, 0.95), d(-0.08, 0.08);
    std::vector<RasterTriangle> tris;
    for (int t = 0; t < count; ++t) {
        const std::array<double, 3> c{u(rng), u(rng), u(rng)};
        RasterTriangle tri;
        for (auto& v : tri)
            for (int a = 0; a < 3; ++a) v[size_t(a)] = c[size_t(a)] + d(rng);
        tris.push_back(tri);
    }
    tris.push_back({{{0.3, 0.3, 0.5}, {0.6, 0.3, 0.5}, {0.3, 0.7, 0.5}}});         // in z = 1/2
    tris.push_back({{{0.25, 0.1, 0.1}, {0.25, 0.4, 0.1}, {0.25, 0.1, 0.35}}});     // in x = 1/4
    tris.push_back({{{0.625, 0.75, 0.2}, {0.8, 0.75, 0.2}, {0.625, 0.75, 0.4}}});  // in y = 3/4
    tris.push_back({{{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {0.3, 0.3, 0.3}}});         // no area
    const double nan = std::numeric_limits<double>::quiet_NaN();
    tris.push_back({{{0.1, 0.1, 0.1}, {nan, 0.2, 0.2}, {0.3, 0.1, 0.3}}});
    return tris;
}

Octree rasterized(const std::vector<RasterTriangle>& tris, int depth, const std::vector<uint8_t>& depths = {}) {
    const FunctionColorSource colour([](const SurfaceSample& s, float* out) {
        for (int c = 0; c < 3; ++c) out[c] = float(s.position[size_t(c)]);
        out[3] = 1.0f;
    });
    RasterInput in;
    in.triangles = tris;
    in.root = kUnit;
    in.depth = depth;
    in.triangleDepths = depths;
    in.color = &colour;
    Result<Octree> tree = rasterizeSurface(in, RasterOptions{});
    EXPECT_TRUE(tree.isOk()) << tree.status().message();
    return std::move(tree).value();
}

// The reference: the keys of the leaves some triangle holds part of, every
// leaf tested against every triangle the rasterizer takes.
std::set<uint64_t> metByBruteForce(const Octree& tree, const std::vector<RasterTriangle>& tris) {
    std::set<uint64_t> met;
    for (const LeafSample& leaf : collectLeaves(tree))
        for (const RasterTriangle& t : tris) {
            if (!isFinite(t[0]) || !isFinite(t[1]) || !isFinite(t[2]) || !hasArea(t)) continue;
            if (cellHoldsPart(inCellUnits(tree.root(), t, leaf.cell.depth), leaf.cell)) {
                met.insert(cellKey(leaf.cell));
                break;
            }
        }
    return met;
}

std::set<uint64_t> leafKeys(const Octree& tree) {
    std::set<uint64_t> keys;
    for (const LeafSample& leaf : collectLeaves(tree)) keys.insert(cellKey(leaf.cell));
    return keys;
}

Octree culled(const Octree& tree, const std::vector<RasterTriangle>& tris, CullReport* report = nullptr) {
    Result<Octree> out = cullToSurface(tree, tris, {}, report);
    EXPECT_TRUE(out.isOk()) << out.status().message();
    return std::move(out).value();
}

// The report adds up: per depth against the trees' own counts.
void expectReportAddsUp(const Octree& before, const Octree& after, const CullReport& r) {
    const OctreeStats a = before.stats(), b = after.stats();
    EXPECT_EQ(r.leavesBefore, a.leaves);
    EXPECT_EQ(r.leavesAfter, b.leaves);
    EXPECT_EQ(r.nodesBefore, a.nodes);
    EXPECT_EQ(r.nodesAfter, b.nodes);
    EXPECT_EQ(r.memoryBytesBefore, a.memoryBytes);
    EXPECT_EQ(r.memoryBytesAfter, b.memoryBytes);
    for (int d = 0; d <= kMaxDepth; ++d) {
        EXPECT_EQ(r.removedLeaves[size_t(d)], a.leavesPerDepth[size_t(d)] - b.leavesPerDepth[size_t(d)]) << d;
        EXPECT_EQ(r.removedNodes[size_t(d)], a.nodesPerDepth[size_t(d)] - b.nodesPerDepth[size_t(d)]) << d;
    }
}

TEST(Cull, TheMeshATreeWasRasterizedFromRemovesNothing) {
    std::mt19937 rng(7);
    const std::vector<RasterTriangle> tris = randomMesh(rng, 150);
    std::vector<uint8_t> local;
    for (size_t t = 0; t < tris.size(); ++t) local.push_back(uint8_t(3 + rng() % 3));
    for (const Octree& tree : {rasterized(tris, 5), rasterized(tris, 5, local)}) {
        CullReport report;
        const Octree out = culled(tree, tris, &report);
        EXPECT_TRUE(out == tree);
        EXPECT_EQ(report.leavesAfter, report.leavesBefore);
        EXPECT_EQ(report.nodesAfter, report.nodesBefore);
        EXPECT_EQ(report.triangles, tris.size());
        EXPECT_EQ(report.skippedTriangles, 2u);
        for (uint64_t b : report.removedBytes) EXPECT_EQ(b, 0u);
    }
}

TEST(Cull, HalfTheMeshRemovesExactlyTheCellsOnlyTheOtherHalfMet) {
    std::mt19937 rng(11);
    const std::vector<RasterTriangle> tris = randomMesh(rng, 200);
    std::vector<uint8_t> local;
    for (size_t t = 0; t < tris.size(); ++t) local.push_back(uint8_t(2 + rng() % 4));
    // Every other triangle goes (the boundary-plane ones included).
    std::vector<RasterTriangle> half;
    for (size_t t = 0; t < tris.size(); t += 2) half.push_back(tris[t]);
    for (const Octree& tree : {rasterized(tris, 5), rasterized(tris, 5, local)}) {
        CullReport report;
        const Octree out = culled(tree, half, &report);
        const std::set<uint64_t> expected = metByBruteForce(tree, half);
        EXPECT_EQ(leafKeys(out), expected);
        EXPECT_GT(expected.size(), 0u);
        EXPECT_LT(expected.size(), tree.leafCount());
        // The whole mesh met every leaf: so each leaf gone was met only by triangles that went.
        EXPECT_EQ(metByBruteForce(tree, tris).size(), tree.leafCount());
        expectReportAddsUp(tree, out, report);
        // Values and the flags of the leaves' parents are the input's.
        for (const LeafSample& leaf : collectLeaves(out)) {
            const Octree::Location at = tree.locate(leaf.cell);
            ASSERT_EQ(at.kind, Octree::Location::Kind::Leaf);
            EXPECT_EQ(0, std::memcmp(leaf.value.data(), tree.leafValue(at.node, at.child), tree.bytesPerValue()));
            EXPECT_EQ(leaf.normalFlags, tree.normalFlags(at.node));
        }
    }
}

// A tree of random leaves at depths 2..6 (no leaf inside another), with
// held values on every third node.
Octree generatedTree(std::mt19937& rng) {
    std::vector<LeafSample> leaves;
    std::set<uint64_t> leafCells, nodeCells;
    for (int n = 0; n < 4000; ++n) {
        LeafSample s;
        const int depth = 2 + int(rng() % 5);
        const uint32_t cells = 1u << depth;
        s.cell = CellCoord{depth, uint32_t(rng() % cells), uint32_t(rng() % cells), uint32_t(rng() % cells)};
        bool free = !leafCells.count(cellKey(s.cell)) && !nodeCells.count(cellKey(s.cell));
        for (int d = 1; free && d < depth; ++d) free = !leafCells.count(cellKey(s.cell.ancestor(d)));
        if (!free) continue;
        leafCells.insert(cellKey(s.cell));
        for (int d = 0; d < depth; ++d) nodeCells.insert(cellKey(s.cell.ancestor(d)));
        for (int c = 0; c < 3; ++c) s.value[size_t(c)] = uint8_t(rng());
        s.normalFlags = uint8_t(rng() & kNormalAll);
        leaves.push_back(s);
    }
    Result<Octree> built = buildOctree(ChannelLayout{}, kUnit, 6, leaves);
    EXPECT_TRUE(built.isOk()) << built.status().message();
    Octree tree = std::move(built).value();
    for (Octree::NodeIndex n = 0; n < tree.nodeCount(); n += 3) {
        const uint8_t held[3] = {uint8_t(n), uint8_t(n >> 8), 77};
        tree.setHeldValue(n, held);
    }
    return tree;
}

TEST(Cull, GeneratedMixedDepthTreeKeepsHeldValuesWhereTheirNodeRemains) {
    std::mt19937 rng(23);
    const Octree tree = generatedTree(rng);
    const std::vector<RasterTriangle> tris = randomMesh(rng, 60);
    CullReport report;
    const Octree out = culled(tree, tris, &report);
    const std::set<uint64_t> expected = metByBruteForce(tree, tris);
    EXPECT_EQ(leafKeys(out), expected);
    EXPECT_GT(expected.size(), 0u);
    EXPECT_LT(expected.size(), tree.leafCount());
    expectReportAddsUp(tree, out, report);
    EXPECT_EQ(report.mipValuesRecomputed, 0u);
    EXPECT_EQ(out.stats().mipValues, 0u);

    // Held values and flags: a node that remains keeps them; a node goes
    // exactly when no kept leaf lies below it.
    const NodeValues was = collectNodeValues(tree), is = collectNodeValues(out);
    size_t heldKept = 0, nodesGone = 0;
    for (const auto& [key, flags] : was.normalFlags) {
        const CellCoord cell = cellFromKey(key);
        const bool remains = out.locate(cell).kind == Octree::Location::Kind::Node && out.locate(cell).cell == cell;
        bool leafBelow = key == 1;  // the root always remains
        for (uint64_t leaf : expected) leafBelow = leafBelow || contains(cell, cellFromKey(leaf));
        EXPECT_EQ(remains, leafBelow) << key;
        if (!remains) {
            ++nodesGone;
            continue;
        }
        EXPECT_EQ(is.normalFlags.at(key), flags);
        const auto held = was.held.find(key);
        EXPECT_EQ(is.held.count(key), held != was.held.end() ? 1u : 0u);
        if (held == was.held.end()) continue;
        EXPECT_EQ(is.held.at(key), held->second);
        ++heldKept;
    }
    EXPECT_GT(heldKept, 0u);
    EXPECT_GT(nodesGone, 0u);
}

// Mip values: kept where no leaf below went, recomputed where one did, so
// the result is what computeMipValues() gives the culled leaves.
TEST(Cull, MipValuesOfNodesThatLostSurfaceAreRecomputed) {
    std::mt19937 rng(5);
    const std::vector<RasterTriangle> tris = randomMesh(rng, 200);
    const std::vector<RasterTriangle> half(tris.begin(), tris.begin() + 100);
    const Octree plain = rasterized(tris, 5);
    Octree mipped = plain;
    computeMipValues(mipped);
    const Octree plainCut = culled(plain, half);
    CullReport report;
    const Octree out = culled(mipped, half, &report);
    Octree expected = plainCut;
    const size_t computed = computeMipValues(expected);
    EXPECT_TRUE(out == expected);
    EXPECT_EQ(out.stats().mipValues, out.nodeCount());
    EXPECT_GT(report.mipValuesRecomputed, 0u);
    EXPECT_LT(report.mipValuesRecomputed, computed);

    // A mip value no average gives, on a node that keeps all its leaves and
    // on one that loses some but remains: the first keeps it, the second not.
    std::vector<CellCoord> removed;
    const std::set<uint64_t> kept = leafKeys(plainCut);
    for (uint64_t key : leafKeys(plain))
        if (!kept.count(key)) removed.push_back(cellFromKey(key));
    struct Cells {
        std::vector<CellCoord>& of;
        void node(Octree::NodeIndex n, const CellCoord& cell) { of[n] = cell; }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    std::vector<CellCoord> cellOf(mipped.nodeCount());
    mipped.visitDepthFirst(Cells{cellOf});
    Octree::NodeIndex losing = 0, keeping = 0;
    for (Octree::NodeIndex n = 1; n < mipped.nodeCount(); ++n) {
        bool loses = false;
        for (const CellCoord& r : removed) loses = loses || contains(cellOf[n], r);
        const Octree::Location now = plainCut.locate(cellOf[n]);
        if (now.kind != Octree::Location::Kind::Node || !(now.cell == cellOf[n])) continue;
        (loses ? losing : keeping) = n;
    }
    ASSERT_NE(losing, 0u);
    ASSERT_NE(keeping, 0u);
    const uint8_t fake[3] = {1, 2, 3};
    mipped.setMipValue(losing, fake);
    mipped.setMipValue(keeping, fake);
    const Octree marked = culled(mipped, half);
    const auto mipAt = [&](const CellCoord& cell) {
        const Octree::Location at = marked.locate(cell);
        return std::vector<uint8_t>(marked.mipValue(at.node), marked.mipValue(at.node) + 3);
    };
    EXPECT_EQ(mipAt(cellOf[keeping]), std::vector<uint8_t>(fake, fake + 3));
    EXPECT_NE(mipAt(cellOf[losing]), std::vector<uint8_t>(fake, fake + 3));
}

// Half-open cells: a triangle in the plane z = 1/2 meets the cells above it
// only, and one that only touches a cell along an edge meets none of it.
TEST(Cull, ASurfaceOnACellBoundaryMeetsTheCellAboveIt) {
    std::vector<LeafSample> leaves(3);
    leaves[0].cell = CellCoord{2, 1, 1, 1};  // z in [1/4, 1/2): below the plane
    leaves[1].cell = CellCoord{2, 1, 1, 2};  // z in [1/2, 3/4): above it
    leaves[2].cell = CellCoord{2, 2, 1, 2};  // x in [1/2, 3/4): the triangle reaches x = 1/2 only
    Result<Octree> tree = buildOctree(ChannelLayout{}, kUnit, 2, leaves);
    ASSERT_TRUE(tree.isOk());
    const RasterTriangle inPlane{{{0.3, 0.3, 0.5}, {0.5, 0.3, 0.5}, {0.3, 0.45, 0.5}}};
    CullReport report;
    const Octree out = culled(*tree, {inPlane}, &report);
    EXPECT_EQ(leafKeys(out), std::set<uint64_t>{cellKey(leaves[1].cell)});
    EXPECT_EQ(report.removedLeaves[2], 2u);
}

TEST(Cull, SameTreeForAnyThreadCount) {
    std::mt19937 rng(3);
    const std::vector<RasterTriangle> tris = randomMesh(rng, 400);
    const std::vector<RasterTriangle> part(tris.begin(), tris.begin() + 150);
    const Octree tree = rasterized(tris, 6);
    std::vector<Octree> outs;
    for (int threads : {1, 2, 4}) {
        tbb::task_arena arena(threads);
        arena.execute([&] { outs.push_back(culled(tree, part)); });
    }
    EXPECT_TRUE(outs[0] == outs[1]);
    EXPECT_TRUE(outs[0] == outs[2]);
    EXPECT_LT(outs[0].leafCount(), tree.leafCount());
}

}  // namespace
}  // namespace octex
