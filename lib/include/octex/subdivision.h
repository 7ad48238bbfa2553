// Subdivision surfaces (issue 16, DESIGN.md §9, paper §3.3): a polygon cage
// refined uniformly with OpenSubdiv (its Far layer), each refined point
// carrying its point on the control hull as its texture-space position, so one
// hull point gets one colour at every level of subdivision and at the limit.
//
// The hull point of a refined vertex is the same topology refined with linear
// weights (OpenSubdiv's face-varying "linear everywhere" rule over the cage's
// vertices): a face point is its face's centroid, an edge point its edge's
// midpoint, a vertex stays where it is. For Catmull-Clark that is the
// bilinear scheme; for Loop, the triangles split at their edges' midpoints.
// So the refined hull is a polyhedral surface on the cage's faces (bilinear
// patches on its quads) whatever the level.
//
// Geometry: the cage's positions refined by the scheme (Catmull-Clark or
// Loop), with the cage's creases and corners (semi-sharp, OpenSubdiv's
// Chaikin rule), boundaries interpolated along their edges ("edge only"),
// and with `limit` the refined vertices pushed to the limit surface. UVs are
// face-varying data refined by OpenSubdiv's "corners plus one" rule (USD's
// default: a UV seam stays sharp at its corners and where three or more of
// its edges meet), and moved to their limit too with `limit`.
//
// Output triangles: each refined quad split along its diagonal from its first
// corner, triangles kept; counter-clockwise as the cage's faces are. A
// refined vertex is one output vertex per distinct UV it has (seams split).
//
// Thread safety: refineCage may be called from any thread; OpenSubdiv's
// error and warning callbacks (process-wide) are routed into the returned
// Status, never to stderr.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octex/status.h"

namespace octex {

enum class SubdivisionScheme { CatmullClark, Loop };

/// "catmull-clark" or "loop".
std::string toString(SubdivisionScheme scheme);
/// The scheme a name above names, or nothing.
std::optional<SubdivisionScheme> parseSubdivisionScheme(const std::string& name);

inline constexpr int kMaxSubdivisionLevel = 8;
/// Faces with more edges than this are refused (a cage of n-gons that large
/// is a malformed file more often than a model).
inline constexpr uint32_t kMaxCageFaceEdges = 64;
/// Refinements that would make more triangles than this are refused before
/// any is made (memory: about 100 bytes a triangle).
inline constexpr uint64_t kMaxRefinedTriangles = uint64_t(32) << 20;

struct SubdivisionOptions {
    SubdivisionScheme scheme = SubdivisionScheme::CatmullClark;
    int level = 2;       ///< uniform refinement levels, 1..kMaxSubdivisionLevel
    bool limit = false;  ///< refined vertices (and UVs) moved to the limit surface
};

/// A crease: the cage edge between two vertices, its sharpness (0 smooth,
/// ≥ 10 infinitely sharp, between: semi-sharp).
struct CageCrease {
    uint32_t a = 0, b = 0;
    float sharpness = 0.0f;
};

/// A corner: a vertex made sharp.
struct CageCorner {
    uint32_t vertex = 0;
    float sharpness = 0.0f;
};

/// A polygon control mesh with face-varying UV sets.
struct PolygonCage {
    std::vector<std::array<double, 3>> positions;  ///< the rest cage (texture space)
    /// Empty, or one per position: the cage posed (animation), refined by the
    /// same rules into RefinedSurface::posedPositions.
    std::vector<std::array<double, 3>> posedPositions;
    std::vector<uint32_t> faceSizes;     ///< corners per face, 3..kMaxCageFaceEdges
    std::vector<uint32_t> faceVertices;  ///< the faces' corners, counter-clockwise from the front
    /// UV sets, each face-varying: values, and one value index per face corner.
    struct UvSet {
        std::vector<std::array<float, 2>> values;
        std::vector<uint32_t> corners;  ///< one per faceVertices entry
    };
    std::vector<UvSet> uvSets;
    std::vector<CageCrease> creases;
    std::vector<CageCorner> corners;
};

/// A refined cage as triangles.
struct RefinedSurface {
    std::vector<std::array<float, 3>> hullPositions;        ///< texture space: the points on the cage
    std::vector<std::array<float, 3>> surfacePositions;     ///< the subdivided rest surface
    std::vector<std::array<float, 3>> posedPositions;       ///< when the cage has posed positions
    std::vector<std::vector<std::array<float, 2>>> uvSets;  ///< per set, one per vertex
    std::vector<std::array<uint32_t, 3>> triangles;
};

/// Refines `cage` by `options` (see the top of this file).
/// InvalidArgument: a level outside 1..kMaxSubdivisionLevel, or a refinement
/// over kMaxRefinedTriangles. InvalidData, one line naming the thing: a face
/// of fewer than 3 or more than kMaxCageFaceEdges corners, a face not a
/// triangle under Loop, an index past the positions or a UV set's values, a
/// UV set without one index per corner, a position or UV not finite, a face
/// using a vertex twice, an edge shared by more than two faces or twice by
/// faces of the same orientation (a non-manifold cage), a crease on an edge
/// no face has, a corner on a missing vertex, a sharpness not finite or
/// negative, or OpenSubdiv refusing the topology (its message).
Result<RefinedSurface> refineCage(const PolygonCage& cage, const SubdivisionOptions& options);

}  // namespace octex
