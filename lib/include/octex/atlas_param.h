// Atlas parameterization (issue 15, DESIGN.md §8; oct2atlas's second step):
// each chart of a segmentation (atlas_charts.h) laid flat in 2D, with no
// flipped triangle and a bounded stretch, ready to be packed.
//
// The map of a chart. A chart whose triangle normals are all within
// planarAngleDegrees of its mean normal is projected onto the plane through
// the origin perpendicular to the mean normal (axes: e1 = the unit vector along
// x × n, y × n or z × n, the axis of the smallest |n| component; e2 = n × e1).
// Any other chart gets a least-squares conformal map (LSCM; Lévy et al. 2002):
// per triangle, in an orthonormal frame of its own plane (right-handed about
// its normal), the residual of the Cauchy-Riemann equations weighted by
// 1 / sqrt(2 · area), summed in least squares over the chart, with two
// vertices pinned at their planar projections (in that projection, the vertex
// farthest from the chart's first vertex, and the one farthest from it); the normal
// equations are solved with Eigen's sparse Cholesky (SimplicialLDLT).
// Every chart's UVs are then scaled so that its UV area equals its surface
// area (one texel density for all charts) and moved so that its smallest u and
// v are 0.
//
// Stretch. Sander et al.'s L2 stretch (2001) of the map from UV to the
// surface, per triangle sqrt((σ1² + σ2²) / 2) of the singular values of its
// Jacobian, combined over the chart as the root of the area-weighted mean of
// the squares. With the UV area equal to the surface area it is 1 for an
// isometry and larger for any distortion (area or angle); it does not depend
// on the scale of the UVs.
//
// Flips and stretch, the rule. A triangle is flipped when its signed UV area
// (u1 - u0)(v2 - v0) - (u2 - u0)(v1 - v0) is not positive (corners in the
// mesh's order; counter-clockwise in (u, v) with v up, so glTF's v-down image
// shows it mirrored, consistently over all charts). Two triangles overlap when
// their UV interiors meet (by more than 1e-9 times the chart's extent, so
// triangles sharing an edge or a vertex and touching only there do not): a
// chart folding over itself in the plane without flipping, as the projection
// of a spiral ramp does. A map is accepted when no triangle flips, its stretch
// is at most maxStretch and no two of its triangles overlap (checked last,
// over a uniform grid of about one triangle per cell). When the chart's map
// (planar or LSCM) is refused, its planar projection is tried instead (the
// fallback of a non-flat chart); when that is refused too, the chart is split
// in two and each half is mapped by the same rule. The split: the triangle
// whose centroid is farthest from the chart's area-weighted centroid and the
// triangle farthest from that one seed a two-source Dijkstra over the chart's
// edge adjacency (edge weight: the distance of the two centroids; ties by
// triangle index), each triangle going to the nearer seed; both halves are
// connected; each half is projected along its own mean normal. A chart of
// one triangle is always mapped by its planar projection, which never flips
// and has stretch 1: so the splitting ends and the output has no flipped or
// overlapping triangle, whatever the input.
//
// Determinism: the result depends only on the arguments; charts are mapped
// in parallel (oneTBB) but each independently, and gathered in chart order:
// the charts of segmentation chart 0 first (a split chart's first half before
// its second), then those of chart 1, and so on.
// Thread safety: no state is kept; the segmentation is only read.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/atlas_charts.h"
#include "octex/status.h"
#include "octex/vec3.h"

namespace octex {

struct ParamOptions {
    /// The largest L2 stretch of a chart's map (>= 1); charts above it are split.
    double maxStretch = 1.5;
    /// Charts whose normals are all within this angle of their mean normal are
    /// projected instead of solved for; in [0, 90).
    double planarAngleDegrees = 10.0;
};

enum class ChartProjection {
    Planar,  ///< projected onto the plane perpendicular to the mean normal
    Lscm,    ///< least-squares conformal map
};

/// One chart laid flat. Its vertices are its own: a welded vertex of the mesh
/// on the boundary of two charts has one vertex in each (a UV seam).
struct ChartUv {
    std::vector<uint32_t> triangles;               ///< input triangle indices
    std::vector<std::array<uint32_t, 3>> corners;  ///< per triangle: its corners' indices into `vertices` and `uvs`
    std::vector<uint32_t> vertices;          ///< per vertex: its welded vertex (ChartSegmentation::weldedPositions)
    std::vector<std::array<double, 2>> uvs;  ///< per vertex; UV area = surface area; smallest u and v are 0
    ChartProjection projection = ChartProjection::Planar;
    uint32_t sourceChart = 0;                  ///< the segmentation's chart it is (part of)
    double area = 0.0;                         ///< surface area (= UV area)
    double stretch = 1.0;                      ///< L2 stretch (>= 1)
    double maxAnisotropy = 1.0;                ///< the largest σ1 / σ2 of its triangles
    std::array<double, 2> extent{{0.0, 0.0}};  ///< largest u and v
};

struct Parameterization {
    std::vector<ChartUv> charts;
    /// Input triangle -> its chart in `charts`, or -1 (degenerate: in no chart).
    std::vector<int32_t> chartOf;
    uint64_t planarCharts = 0, lscmCharts = 0;
    uint64_t splits = 0;            ///< charts split in two (each adds one chart)
    uint64_t refusedLscmFlips = 0;  ///< LSCM maps refused for a flipped triangle (or a failed solve)
    uint64_t refusedStretch = 0;    ///< maps refused for stretch over the bound
    uint64_t refusedOverlaps = 0;   ///< maps refused for UV triangles overlapping (folding over)
    double maxStretch = 1.0;        ///< over the charts
    double meanStretch = 1.0;       ///< the root of the area-weighted mean of the charts' squared stretch
};

/// Twice the signed area of UV triangle (a, b, c): positive when counter-clockwise.
double signedUvArea(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c);

/// The singular values σ1 >= σ2 of the Jacobian of the affine map from UV
/// triangle (q0, q1, q2) onto surface triangle (p0, p1, p2); {inf, inf} when
/// the UV triangle has no area.
std::array<double, 2> uvToSurfaceSingularValues(const std::array<Vec3d, 3>& p,
                                                const std::array<std::array<double, 2>, 3>& q);

/// Every chart of `segmentation` laid flat by the rules above.
/// InvalidArgument for an option outside its range; Internal if the
/// segmentation is inconsistent (a chart naming a degenerate triangle).
Result<Parameterization> parameterizeCharts(const ChartSegmentation& segmentation, const ParamOptions& options = {});

}  // namespace octex
