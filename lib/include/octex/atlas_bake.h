// Atlas baking (issue 15, DESIGN.md §8; oct2atlas's fourth step): every
// texel of packed charts (atlas_pack.h) read from the octree texture at the
// surface point it shows.
//
// Where a texel reads. Texel (i, j) of a map stands for its centre
// (i + ½, j + ½) in texel space (atlas_pack.h). A texel of a chart's
// footprint whose centre lies in one of the chart's triangles (in texel
// space, edges included) reads the surface point with the same barycentric
// coordinates on that triangle in texture space. Every other texel of the
// chart, its gutter and the footprint texels its triangles only graze, reads
// the surface just outside the chart's edge, so that bilinear filtering and
// mipmaps of the map see the colour the surface really has across the seam,
// not a copy of the edge texel:
//  - its nearest triangle of the chart (by distance in texel space; ties: the
//    chart's earlier triangle) and the nearest point on it are found;
//  - where that point lies on an edge of the triangle that no other triangle
//    of the chart shares, and a triangle of another chart (or a degenerate
//    one's neighbour, skipped) shares it on the mesh (welded vertices), the
//    texel's offset from the edge is laid onto that neighbour: the point on
//    the edge, plus the texel's distance from the edge (in surface units, by
//    the triangle's own texel-to-surface map) along the neighbour's plane,
//    away from the edge, clamped into the neighbour (its nearest point);
//    the first such neighbour in triangle order when there are several;
//  - elsewhere (an open boundary, a vertex of the chart, an edge shared
//    inside the chart) the nearest point itself.
//
// What it reads. The filtered look-up (Sampler::sample with a width, lookup.h)
// over the texel's footprint: `width` = one texel's edge in surface units
// (1 / texelsPerUnit). The values are linear (as the look-up returns them);
// a texel whose look-up finds no colour (NaN: the texture has no cell there,
// e.g. a mesh that is not the one the texture was made from) is counted and
// left at 0, as is every texel outside all charts.
//
// Determinism: the values depend only on the arguments (sampleBatch's values
// do not depend on its threads).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "octex/atlas_charts.h"
#include "octex/atlas_pack.h"
#include "octex/atlas_param.h"
#include "octex/lookup.h"
#include "octex/status.h"

namespace octex {

struct AtlasBakeOptions {
    Filter filter = Filter::Smooth;
    /// Called now and then with (texels done, texels in all); may be empty.
    std::function<void(uint64_t, uint64_t)> progress;
};

/// What a texel of a map is.
enum class AtlasTexel : uint8_t {
    Empty = 0,      ///< outside every chart
    Gutter = 1,     ///< in a chart's gutter
    Footprint = 2,  ///< in a chart's footprint
};

/// The baked maps.
struct AtlasBake {
    uint32_t size = 0;      ///< every map's edge
    uint32_t channels = 0;  ///< the texture's channels
    /// Per map: size² texels of `channels` linear floats, row 0 at the top.
    std::vector<std::vector<float>> maps;
    /// Per map: size² AtlasTexel values.
    std::vector<std::vector<AtlasTexel>> kinds;
    uint64_t footprintTexels = 0, gutterTexels = 0;
    /// Footprint texels whose look-up found no colour, and the surface area
    /// they stand for: a texel whose centre a triangle holds stands for the
    /// triangle's area over the number of centres it holds (triangles holding
    /// no centre, smaller than a texel, count for nothing).
    uint64_t uncolouredTexels = 0;
    double uncolouredArea = 0.0;
    double surfaceArea = 0.0;  ///< of all charts
};

/// Bakes `texture` into the maps of `packing`: the texels of
/// packing.charts[c] (footprint and gutter, as atlas_pack.h defines them)
/// read the surface of param.charts[c] over segmentation.weldedPositions,
/// which must be texture-space positions. InvalidArgument when the three do
/// not fit together (chart counts, vertex counts); the look-up's errors.
Result<AtlasBake> bakeAtlas(const TextureAccess& texture, const ChartSegmentation& segmentation,
                            const Parameterization& param, const Packing& packing,
                            const AtlasBakeOptions& options = {});

}  // namespace octex
