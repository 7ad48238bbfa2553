// Triangle versus axis-aligned box: an overlap test and clipping (DESIGN.md §7).
//
// Both work in double precision on closed boxes: a triangle that only touches
// a box (along a face, an edge or at a point) overlaps it, and clipping it
// gives the (possibly degenerate, zero-area) touching part. "Exact" means the
// separating-axis test checks every axis that can separate a triangle from a
// box; the only error left is the rounding of the double arithmetic, which can
// decide a pair that touches to within a few ulps either way.
//
// Thread safety: the functions are pure and may be called concurrently.
#pragma once

#include <array>
#include <cstddef>

#include "octex/vec3.h"

namespace octex {

/// Whether triangle (a, b, c) and the closed box [boxMin, boxMax] share a point.
///
/// Separating axis theorem (Akenine-Möller, "Fast 3D triangle-box overlap
/// testing"): the 3 box axes, the triangle's normal and the 9 cross products of
/// the triangle's edges with the box axes. A pair is separated only where the
/// projections are strictly apart, so touching counts as overlap. Degenerate
/// triangles (a segment or a point) are handled: their zero axes never separate
/// and the remaining axes are the complete set for a segment or a point.
/// Precondition: finite coordinates, boxMin <= boxMax per axis.
bool triangleBoxOverlap(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& boxMin, const Vec3d& boxMax);

/// One vertex of a clipped polygon: its position and its barycentric
/// coordinates w.r.t. the original triangle (a, b, c), so that
/// position = bary[0]·a + bary[1]·b + bary[2]·c (to rounding) and any
/// per-corner attribute (UVs, ...) can be interpolated the same way.
struct ClipVertex {
    Vec3d position{};
    std::array<double, 3> bary{};
};

/// The part of a triangle inside a box: a convex polygon.
struct ClippedPolygon {
    /// A triangle clipped by 6 planes has at most 3 + 6 vertices.
    static constexpr size_t kMaxVertices = 9;
    std::array<ClipVertex, kMaxVertices> vertices{};
    size_t count = 0;   ///< 0: the triangle misses the box
    double area = 0.0;  ///< 0 for a miss or a touching (degenerate) part

    bool empty() const { return count == 0; }
};

/// Clips triangle (a, b, c) to the closed box [boxMin, boxMax] (Sutherland–
/// Hodgman against the 6 planes, in the triangle's vertex order). Vertices
/// created on a plane get that plane's coordinate exactly, so they lie in the
/// box. Consecutive duplicate vertices may remain where the triangle touches a
/// plane; they do not change the area. Precondition: finite coordinates.
ClippedPolygon clipTriangleToBox(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& boxMin,
                                 const Vec3d& boxMax);

/// The steps clipTriangleToBox() takes, for a caller that clips many boxes
/// sharing planes (triangle_cells.h's forEachCellPart): the vertex buffers
/// hold kClipBufferVertices (one more than kMaxVertices, for safety).
inline constexpr size_t kClipBufferVertices = ClippedPolygon::kMaxVertices + 1;
/// The polygon `in` (n vertices) clipped to the closed half-space of one plane
/// of the box: plane 2·axis is axis >= boxMin, 2·axis + 1 is axis <= boxMax.
/// Writes the vertices to `out` and returns their number. clipTriangleToBox
/// applies planes 0..5 in order, stopping when nothing is left; a new vertex's
/// coordinates on the earlier axes are kept within the box's bounds there.
size_t clipToBoxPlane(const ClipVertex* in, size_t n, int plane, const Vec3d& boxMin, const Vec3d& boxMax,
                      ClipVertex* out);
/// The clipped polygon of n vertices (at most kMaxVertices of them kept) and its area.
ClippedPolygon finishClip(const ClipVertex* vertices, size_t n);

/// Whether the part of a triangle clipped to a cell belongs to that cell, with
/// cells half-open like RootCube::cellAt ([min, max) per axis): the part has
/// area, and does not lie wholly in one of the cell's upper faces (x, y or z =
/// boxMax), which belong to the next cell. So a surface on a cell boundary
/// fills one layer of cells, not two, and a cell it only touches along an edge
/// or at a point holds none of it.
bool cellOwnsPart(const ClippedPolygon& part, const Vec3d& boxMax);

}  // namespace octex
