// Atlas charts (issue 15, DESIGN.md §8; oct2atlas's first step): a triangle
// mesh cut into charts, connected pieces each nearly flat and compact enough to
// be laid flat in 2D (atlas_param.h) with little stretch.
//
// Any triangle soup. Positions are welded first: vertices closer than the
// weld tolerance become one (the lowest index of a group stands for it), so
// duplicated vertices join their triangles. Two triangles are neighbours when
// they share an edge of welded vertices, whatever the number of triangles on
// that edge (non-manifold edges); a T-junction joins nothing (the triangles
// meet on no common edge), so charts may end there. A triangle is degenerate,
// and in no chart, when a corner is not finite, two of its corners weld to one
// vertex, or its area is at most minRelativeArea times the square of the
// bounding-box diagonal (zero-area triangles): every other triangle is in
// exactly one chart.
//
// The growth rule. Charts are grown one at a time. The seed is the
// unassigned triangle of largest area (ties: the lowest index). Neighbours of
// the chart are taken in order of the distance of their centroid from the
// seed's (ties: the lowest index), so a chart grows as a disc over the surface.
// A neighbour joins when
//  - normal deviation: after it joins, every triangle of the chart is within
//    maxNormalAngleDegrees of the chart's mean normal (the area-weighted sum of
//    the unit normals, normalized). This is checked with a bound (the largest
//    angle at the last exact count plus the angle the mean has turned since),
//    recounted over the chart only when the bound would refuse it, so the rule
//    holds exactly at the end;
//  - compactness: the chart's perimeter² / (4π · area) (1 for a disc; edges
//    inside the chart do not count) stays at most maxCompactness, or does not
//    grow by the join (so a chart of slivers can start);
//  - the chart stays edge-manifold and oriented: no edge gets a third triangle
//    of the chart, and a neighbour is refused across an edge that both
//    triangles run in the same direction (wound the other way);
//  - no crease: the neighbour's normal is within maxNormalAngleDegrees of the
//    normal of every chart triangle it shares an edge with (so a cube's faces
//    stay apart at any bound below 90°, although two of them would fit a mean
//    normal within 45°).
// A neighbour refused is not tried again for that chart. Growth ends when no
// neighbour is left; the next seed starts the next chart.
//
// The merge. Greedy growth leaves slivers between the charts it grew first.
// So once every triangle is in a chart, the charts are taken by increasing
// area (ties: the lower number), each merged into the neighbouring chart with
// the longest shared boundary (ties: the lower number) for which the union
// keeps the rules above: every triangle within the bound of the union's mean
// normal, edge-manifold, oriented, no crease on the shared edges, and a
// compactness at most maxCompactness or at most that of the chart merged into (the angle
// checked with the charts' bounds first, recounted only when they refuse, as in
// the growth). A chart merged into gets the union's mean normal and may take
// more charts later; the charts left keep the order they were grown in.
//
// Determinism: the result depends only on the arguments; the segmentation is
// sequential (no threads), in an order fixed by the indices above.
// Thread safety: no state is kept.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/status.h"
#include "octex/vec3.h"

namespace octex {

struct ChartOptions {
    /// The largest angle between a triangle's normal and its chart's mean normal.
    /// In (0, 180); below 90 keeps every chart free of flips under projection
    /// onto its mean plane (atlas_param.h's fallback).
    double maxNormalAngleDegrees = 75.0;
    /// The largest perimeter² / (4π · area) of a chart (see the growth rule); >= 1.
    double maxCompactness = 8.0;
    /// Vertices closer than this times the bounding-box diagonal are welded; >= 0.
    double weldRelativeTolerance = 1e-6;
    /// Triangles of at most this area times the squared diagonal are degenerate; >= 0.
    double minRelativeArea = 1e-14;
};

/// One chart: connected triangles (by edges) of one orientation.
struct Chart {
    /// Input triangle indices, in the order they joined (the seed first; a merged chart's after).
    std::vector<uint32_t> triangles;
    Vec3d meanNormal{{0.0, 0.0, 0.0}};   ///< unit length: the area-weighted mean of the unit normals
    double area = 0.0;                   ///< in the positions' units squared
    double perimeter = 0.0;              ///< the length of its boundary edges
    double maxNormalAngleDegrees = 0.0;  ///< of its triangles to meanNormal
};

/// The charts of a mesh, with the welded vertices they are made of.
struct ChartSegmentation {
    std::vector<Vec3d> weldedPositions;                    ///< one per welded vertex
    std::vector<uint32_t> weldedVertexOf;                  ///< input vertex -> welded vertex
    std::vector<std::array<uint32_t, 3>> weldedTriangles;  ///< input triangles over welded vertices
    /// Input triangle -> its unit normal (zeros for a degenerate triangle).
    std::vector<Vec3d> triangleNormals;
    std::vector<Chart> charts;
    /// Input triangle -> its chart, or -1 for a degenerate triangle.
    std::vector<int32_t> chartOf;
    uint64_t degenerateTriangles = 0;
    uint64_t nonManifoldEdges = 0;  ///< welded edges with three triangles or more
    uint64_t mergedCharts = 0;      ///< charts merged into a neighbour after the growth
};

/// The unit normal of a triangle, or zeros when it has no area.
Vec3d triangleNormal(const Vec3d& a, const Vec3d& b, const Vec3d& c);

/// The angle in degrees between two unit vectors (0 to 180, clamped against rounding).
double angleDegrees(const Vec3d& a, const Vec3d& b);

/// The charts of the triangles over `positions`, by the rules above.
/// InvalidArgument for an index out of range, more than 2^31 - 1 triangles or
/// 2^32 - 2 vertices, or an option outside its range.
Result<ChartSegmentation> segmentCharts(const std::vector<std::array<float, 3>>& positions,
                                        const std::vector<std::array<uint32_t, 3>>& triangles,
                                        const ChartOptions& options = {});

}  // namespace octex
