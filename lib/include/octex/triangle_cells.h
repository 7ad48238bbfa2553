// Which cells of an octree level hold part of a triangle: the one rule the
// rasterizer (rasterize.h) fills cells by and culling (cull.h) keeps them by.
//
// A triangle is worked on in the cell units of a depth (RootCube::cellUnits),
// where cell (i, j, k) is the box [i, i+1] × [j, j+1] × [k, k+1] exactly, so
// that which cell holds a part of the surface agrees with Octree::locate bit
// for bit. A cell holds part of the triangle when the triangle overlaps its
// closed box (triangleBoxOverlap), and the part clipped to it
// (clipTriangleToBox) belongs to the half-open cell (cellOwnsPart): it has
// area and does not lie wholly in one of the cell's upper faces. A cell the
// triangle only touches along an edge or at a point holds none of it.
//
// Cell units of consecutive depths differ by a factor of two exactly (the
// scaling by a power of two rounds nothing), so the rule decides a cell the
// same whichever depth a caller converted from, as long as it converts with
// inCellUnits().
//
// Thread safety: the functions are pure and may be called concurrently.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>

#include "octex/cell.h"
#include "octex/triangle_box.h"

namespace octex {

/// A triangle: its corners in texture space (or, after inCellUnits(), in the
/// cell units of one depth).
using RasterTriangle = std::array<std::array<double, 3>, 3>;

/// Whether a triangle with finite corners has area as the rasterizer counts
/// it: |ab × ac| > 1e-14 · longest edge² (else it is degenerate and skipped,
/// RasterReport::skippedDegenerate in rasterize.h).
bool hasArea(const RasterTriangle& tri);

/// `tri` (texture space) in the cell units of `depth` (0..kMaxDepth) of `root`.
RasterTriangle inCellUnits(const RootCube& root, const RasterTriangle& tri, int depth);

/// The cells of one depth that may hold part of a triangle: [lo, hi] per axis.
struct CellRange {
    std::array<int64_t, 3> lo{}, hi{};
};

/// The cells of `depth` that may hold part of `tri` (in its cell units): its
/// bounding box, clamped to the cube; nothing when that is empty. Every cell
/// cellHoldsPart() accepts lies in it (cells are half-open: a triangle
/// reaching up to a boundary has no area above it).
std::optional<CellRange> candidateCells(const RasterTriangle& tri, int depth);

/// Whether `cell` holds part of `tri` (in the cell units of cell.depth) by the
/// rule above. `part`, when given, gets the clipped part on success (and
/// something unspecified otherwise).
bool cellHoldsPart(const RasterTriangle& tri, const CellCoord& cell, ClippedPolygon* part = nullptr);

/// Calls visit(cell, part) for every cell of `depth` in `range` that holds
/// part of `tri` (in the cell units of `depth`), with the part: the cells and
/// parts cellHoldsPart() gives, bit for bit, in the order of i, then j, then
/// k. Faster than cellHoldsPart() on each cell of the range: the triangle is
/// clipped to each slab of cells once (the x planes, then within a slab the y
/// planes of each row, then the z planes of each cell: clipTriangleToBox's
/// steps in its order, so the same polygons), each row only over the slab's
/// part's extent, and the overlap test is made only where a part was kept.
void forEachCellPart(const RasterTriangle& tri, int depth, const CellRange& range,
                     const std::function<void(const CellCoord&, const ClippedPolygon&)>& visit);

}  // namespace octex
