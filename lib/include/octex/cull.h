// Culling a texture to a surface (DESIGN.md §6; paper §4.1, "cull cells no
// surface meets"): the leaves of a tree that no triangle of a mesh has a part
// in are removed, and the nodes left without a leaf below them go.
//
// The rule. A leaf is kept when some triangle holds part of it by exactly the
// rule the rasterizer fills cells by (cellHoldsPart(), triangle_cells.h, in
// the cell units of the leaf's own depth, whatever its depth): a cell the
// triangle only touches along an edge or at a point, or in one of its upper
// faces, is not met. Triangles the rasterizer skips (a non-finite corner, no
// area: hasArea()) meet nothing. So a tree rasterized from a mesh
// (rasterizeSurface(), uv2oct) loses nothing when culled with that mesh, and
// one culled with part of it loses exactly the cells only the rest met.
//
// The edit goes through the tree-editing module (tree_edit.h): the kept
// leaves and the node values are rebuilt with rebuildOctree(). Nodes that
// remain keep their held values and normal flags (flags of surface that was
// removed stay set: they still bound the normals below). Mip values: a node
// whose subtree lost no leaf keeps its mip value; one that lost a leaf and had
// a mip value gets the average of the leaves left below it instead
// (nodeAverages(), mip.h: what computeMipValues() gives a tree without mip
// values). So the result has mip values exactly where the input had them
// (ready to pack when the input was), and culling a tree whose mip values
// computeMipValues() made equals culling it without them and then calling
// computeMipValues().
//
// Speed. Each triangle descends the tree from the root, into the nodes whose
// box it overlaps (triangleBoxOverlap, on the box grown by a margin of 1e-9
// of a cell so that rounding cannot skip a leaf the rule accepts), and tests
// the leaves it reaches with the rule; a leaf already met is not tested
// again. Triangles are spread over oneTBB's threads.
//
// Determinism: the result depends only on the arguments (a leaf is kept when
// any triangle meets it, whichever thread finds it first), not on the thread
// count or schedule.
// Thread safety: no state is kept; the tree is only read.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "octex/cell.h"
#include "octex/octree.h"
#include "octex/status.h"
#include "octex/tree_edit.h"
#include "octex/triangle_cells.h"

namespace octex {

struct CullOptions {
    OctreeLimits limits;  ///< on the rebuilt tree
    /// Only the leaves this accepts may be removed (called once per leaf, on
    /// the calling thread); the others are kept unseen, and triangles descend
    /// only into nodes above a candidate. Empty: every leaf is a candidate.
    /// (oct-paint-merge culls the leaves its merge made.)
    LeafPredicate candidates;
    /// Called as triangles are done, from worker threads (so it must be
    /// thread-safe), with the triangles done so far and the total; may be empty.
    std::function<void(uint64_t done, uint64_t total)> progress;
};

/// What cullToSurface() removed, per depth (the root at 0) and in all.
struct CullReport {
    uint64_t triangles = 0;         ///< triangles given
    uint64_t skippedTriangles = 0;  ///< of them: a non-finite corner or no area (hasArea())
    uint64_t leavesBefore = 0, leavesAfter = 0;
    uint64_t nodesBefore = 0, nodesAfter = 0;
    std::array<uint64_t, kMaxDepth + 1> removedLeaves{};
    std::array<uint64_t, kMaxDepth + 1> removedNodes{};
    /// Bytes in memory of the cells removed at each depth: a leaf's value
    /// (bytesPerValue()), a node's 11 bytes of masks, flags and indices plus
    /// its slot in each node-value array the input has (held, mip).
    std::array<uint64_t, kMaxDepth + 1> removedBytes{};
    uint64_t memoryBytesBefore = 0, memoryBytesAfter = 0;  ///< Octree::memoryBytes()
    uint64_t mipValuesRecomputed = 0;                      ///< nodes that lost a leaf and had a mip value
};

/// `tree` without the leaves no triangle of `triangles` (texture space)
/// meets, by the rule above. The result equals `tree` when every leaf is met.
/// `report`, when given, is filled in on success. InvalidArgument for more
/// than 2^32 - 1 triangles; LimitExceeded past options.limits.
Result<Octree> cullToSurface(const Octree& tree, const std::vector<RasterTriangle>& triangles,
                             const CullOptions& options = {}, CullReport* report = nullptr);

}  // namespace octex
