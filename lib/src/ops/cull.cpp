// Culling a tree to a surface (see cull.h).
#include "octex/cull.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <string>
#include <unordered_set>

#include "octex/mip.h"
#include "octex/tree_edit.h"
#include "octex/triangle_box.h"
#include "octex/vec3.h"

namespace octex {
namespace {

// How far a node's box is grown for the descent, in cells of its depth.
constexpr double kDescentMargin = 1e-6;

// Marks the leaves of a tree that triangles meet (cull.h's rule).
class LeafMarker {
public:
    /// `open`: by node number, whether a triangle descends into the node (empty: every node).
    LeafMarker(const Octree& tree, std::vector<std::atomic<uint8_t>>& met, const std::vector<uint8_t>& open)
        : m_tree(tree), m_met(met), m_open(open) {}

    // `tri` in texture space.
    void mark(const RasterTriangle& tri) const {
        std::array<RasterTriangle, kMaxDepth + 1> units;  // tri in the cell units of each depth
        for (int d = 1; d <= m_tree.maxDepth(); ++d) units[size_t(d)] = inCellUnits(m_tree.root(), tri, d);
        visit(Octree::kRoot, CellCoord{}, units);
    }

private:
    void visit(Octree::NodeIndex n, const CellCoord& cell,
               const std::array<RasterTriangle, kMaxDepth + 1>& units) const {
        const uint8_t mask = m_tree.childMask(n), leaves = m_tree.leafMask(n);
        for (int c = 0; c < 8; ++c) {
            if (!(mask >> c & 1u)) continue;
            const CellCoord child = cell.child(c);
            const RasterTriangle& tri = units[size_t(child.depth)];
            if (leaves >> c & 1u) {
                std::atomic<uint8_t>& met = m_met[m_tree.leafIndex(n, c)];
                if (!met.load(std::memory_order_relaxed) && cellHoldsPart(tri, child))
                    met.store(1, std::memory_order_relaxed);
            } else if (const Octree::NodeIndex m = m_tree.childNode(n, c);
                       (m_open.empty() || m_open[m]) && overlapsGrown(tri, child)) {
                visit(m, child, units);
            }
        }
    }

    // Whether `tri` (in cell's units) overlaps cell's box grown by kDescentMargin.
    static bool overlapsGrown(const RasterTriangle& tri, const CellCoord& cell) {
        const Vec3d lo{double(cell.i) - kDescentMargin, double(cell.j) - kDescentMargin,
                       double(cell.k) - kDescentMargin};
        const Vec3d hi{double(cell.i) + 1.0 + kDescentMargin, double(cell.j) + 1.0 + kDescentMargin,
                       double(cell.k) + 1.0 + kDescentMargin};
        return triangleBoxOverlap(tri[0], tri[1], tri[2], lo, hi);
    }

    const Octree& m_tree;
    std::vector<std::atomic<uint8_t>>& m_met;
    const std::vector<uint8_t>& m_open;
};

// Marks the leaves `candidates` refuses as met, and returns by node number
// whether a node has a candidate leaf below it.
std::vector<uint8_t> markNonCandidates(const Octree& tree, const LeafPredicate& candidates,
                                       std::vector<std::atomic<uint8_t>>& met) {
    std::vector<uint8_t> open(tree.nodeCount(), 0);
    const auto visit = [&](auto&& self, Octree::NodeIndex n, const CellCoord& cell) -> bool {
        bool any = false;
        for (int c = 0; c < 8; ++c) {
            if (!(tree.childMask(n) >> c & 1u)) continue;
            if (tree.leafMask(n) >> c & 1u) {
                const uint32_t leaf = tree.leafIndex(n, c);
                if (candidates(cell.child(c), tree.leafValue(leaf)))
                    any = true;
                else
                    met[leaf].store(1, std::memory_order_relaxed);
            } else {
                any = self(self, tree.childNode(n, c), cell.child(c)) || any;
            }
        }
        open[n] = any ? 1 : 0;
        return any;
    };
    visit(visit, Octree::kRoot, CellCoord{});
    return open;
}

}  // namespace

Result<Octree> cullToSurface(const Octree& tree, const std::vector<RasterTriangle>& triangles,
                             const CullOptions& options, CullReport* report) {
    if (triangles.size() > size_t(UINT32_MAX))
        return invalidArgument("cull: " + std::to_string(triangles.size()) + " triangles (at most 2^32 - 1)");
    CullReport rep;
    rep.triangles = triangles.size();
    std::vector<uint32_t> valid;
    valid.reserve(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t) {
        const RasterTriangle& tri = triangles[t];
        if (isFinite(tri[0]) && isFinite(tri[1]) && isFinite(tri[2]) && hasArea(tri))
            valid.push_back(uint32_t(t));
        else
            ++rep.skippedTriangles;
    }

    // The leaves met, by leaf index: any triangle's mark counts, so the set
    // does not depend on the schedule.
    std::vector<std::atomic<uint8_t>> met(tree.leafCount());
    const std::vector<uint8_t> open =
        options.candidates ? markNonCandidates(tree, options.candidates, met) : std::vector<uint8_t>();
    const LeafMarker marker(tree, met, open);
    std::atomic<uint64_t> done{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, valid.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t v = r.begin(); v != r.end(); ++v) marker.mark(triangles[valid[v]]);
        const uint64_t now = done += r.size();
        if (options.progress) options.progress(now, valid.size());
    });

    const OctreeStats before = tree.stats();
    const size_t bytesPerValue = tree.bytesPerValue();
    NodeValues carried = collectNodeValues(tree);
    // Nodes above a removed leaf: their mip values are averages of surface that is gone.
    std::unordered_set<uint64_t> changed;
    std::vector<LeafSample> kept = filterLeaves(collectLeaves(tree), [&](const CellCoord& cell, const uint8_t*) {
        const Octree::Location at = tree.locate(cell);
        if (met[tree.leafIndex(at.node, at.child)].load(std::memory_order_relaxed)) return true;
        ++rep.removedLeaves[size_t(cell.depth)];
        rep.removedBytes[size_t(cell.depth)] += bytesPerValue;
        for (uint64_t key = cellKey(cell) >> 3; changed.insert(key).second && key > 1;) key >>= 3;
        return false;
    });
    std::unordered_set<uint64_t> stale;  // of them, those that had a mip value
    for (uint64_t key : changed)
        if (carried.mip.erase(key) > 0) stale.insert(key);
    OCTEX_ASSIGN_OR_RETURN(Octree culled, rebuildOctree(tree.layout(), tree.root(), tree.maxDepth(), std::move(kept),
                                                        carried, options.limits));
    if (!stale.empty()) rep.mipValuesRecomputed = recomputeMipValues(culled, stale);

    const OctreeStats after = culled.stats();
    const uint64_t nodeBytes = sizeof(NodeHeader) + 2 * sizeof(uint32_t) + (before.heldValues > 0 ? bytesPerValue : 0) +
                               (before.mipValues > 0 ? bytesPerValue : 0);
    for (int d = 0; d <= kMaxDepth; ++d) {
        rep.removedNodes[size_t(d)] = before.nodesPerDepth[size_t(d)] - after.nodesPerDepth[size_t(d)];
        rep.removedBytes[size_t(d)] += rep.removedNodes[size_t(d)] * nodeBytes;
    }
    rep.leavesBefore = before.leaves;
    rep.leavesAfter = after.leaves;
    rep.nodesBefore = before.nodes;
    rep.nodesAfter = after.nodes;
    rep.memoryBytesBefore = before.memoryBytes;
    rep.memoryBytesAfter = after.memoryBytes;
    if (report != nullptr) *report = rep;
    return culled;
}

}  // namespace octex
