// Generated subdivision cages for tests and examples (issue 16, DESIGN.md §9):
// small UV-mapped control meshes with a base colour map, the input
// octex-sample-asset --cage writes as OBJ.
//
// Catmull-Clark: a box of side 2 about the origin with its top corner at
// (1, 1, 1) cut off, so it has 3 quads, 3 pentagons and a triangle; the four
// bottom edges are infinitely sharp creases (10), one vertical edge
// semi-sharp (2), and the bottom corner at (-1, -1, -1) a sharp corner.
// Loop: an octahedron of radius 1 about the origin (8 triangles), one edge
// creased (10).
//
// UVs: every face its own island, in its own cell of a grid over the map (a
// regular polygon, or the square of a quad, inside the cell with a margin of
// a fifth of it), so every edge is a UV seam. The map paints each whole cell
// (the margin too) with its face's colour, a checker over the cell of 8 × 8
// squares, brighter and darker, and a gradient along v: a pattern with hard
// edges where subdivision's smoothing of the UVs shows.
#pragma once

#include <cstdint>

#include "octex/mesh.h"
#include "octex/status.h"
#include "octex/subdivision.h"

namespace octex {

struct SampleCage {
    PolygonCage cage;  ///< UV set 0 as above; v down from the top of the map (glTF's convention)
    Image baseColor;   ///< textureSize², RGB8, sRGB-encoded
};

/// The cage for `scheme`, with a map of `textureSize` texels a side
/// (64..8192; InvalidArgument otherwise).
Result<SampleCage> makeSampleCage(SubdivisionScheme scheme, int textureSize = 512);

}  // namespace octex
