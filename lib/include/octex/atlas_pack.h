// Atlas packing (issue 15, DESIGN.md §8; oct2atlas's third step): the charts
// of a parameterization (atlas_param.h) scaled to one texel density, rotated
// for fit and placed without overlap, each inside a gutter of its own, in one
// or more square maps.
//
// Texel space. A map is `size` × `size` texels; texel (i, j) covers
// [i, i + 1) × [j, j + 1), x to the right, y down from the top row (glTF's
// v = 0 is the top: a glTF UV is the texel position divided by size). A
// chart's UV (ChartUv::uvs, surface units, v up) goes to texel space by a
// rotation about the origin, the scale texelsPerUnit, a flip of v (y = -v,
// so a chart counter-clockwise with v up is seen unmirrored in the image)
// and a translation: orientation and angles are kept, the chart is not
// mirrored.
//
// Footprint and gutter. A chart's footprint is the set of texels its
// triangles overlap (a texel square meeting a triangle, edges included, even
// a triangle of no texel's centre). Its gutter is every texel within
// `padding` texels of the footprint (Chebyshev distance, so the 8-neighbours
// at 1) and not in it. The footprint and gutter of two charts never share a
// texel, so each texel of a map belongs to at most one chart, and a chart
// stays `padding` texels clear of a map's edge too.
//
// Rotation. Each chart is turned to the smallest-area rectangle around its
// convex hull (rotating calipers), then by the multiple of 90° that the
// placement finds best.
//
// Placement. Charts are placed one at a time, each in the first map where
// it fits (a chart that fits none opens a new one), by two rules:
//  - large charts, whose mask (footprint with gutter) spans more than 112 × 112
//    texels of its box, come first, by their box's shorter side (longest
//    first, ties: the larger footprint, then the lower chart number), each
//    dropped onto the map's skyline (per column, the row below which
//    everything is free): at the lowest position where every column of its
//    mask lies below the skyline, the leftmost of those, columns tried every
//    max(1, width / 8) texels and then one by one around the best; of the
//    four quarter turns the one whose mask ends highest (ties: the smaller
//    turn). What lies under a dropped chart's overhangs is left for the small
//    charts;
//  - the small charts follow, largest footprint first (ties: the lower chart
//    number), each at the first position in scan order (top to bottom, then
//    left to right, of the top-left corner of its box) where its mask
//    overlaps nothing placed yet, holes under the skyline included; of the
//    four quarter turns the one placed first in that order (ties: the smaller
//    turn). Each map is a bit per texel; candidate positions come from a
//    pyramid of free squares (sides 1 to 16, then four a doubling): a
//    position is tested run by run only where the map has free squares under
//    the largest solid square centred in the chart's mask and under the
//    largest in each of the mask's outer thirds. The four turns are searched
//    at once.
// The skyline keeps large charts fast to place (first fit over a filling map
// tests millions of positions); first fit packs the many small charts into
// what is left (FlightHelmet: utilization 0.79 at its finest cell's density).
//
// Searches. With texelsPerUnit 0 the density is searched down from an upper
// bound (the maps' area over the charts', the longest chart side) by steps of
// 15 % until everything fits one map, then bisected until the densities that
// fit and fail are within 1/256 of each other: the packing returned is the
// one found at the largest density that fitted. With size 0 the edge is
// searched alike over multiples of 4 twice: first the smallest at which the
// large charts alone fit (up from the larger of the widest chart and the
// square root of the footprints' and gutters' texels, by about 6 %, then cut
// in thirds, the two inner sizes packed at once, until the sizes that fit
// and fail are within 4 texels or 1/128 of the size), then from there the
// smallest at which everything fits (up by about 1.5 %, then cut alike).
// Placing the large charts is quick, and a map too small for them is too
// small for all: most sizes are refused without placing the small charts.
// Both searches assume the fit is monotone, which the greedy placement
// nearly is.
//
// The result depends only on the arguments (rasterizing is parallel, the
// placement sequential). Thread safety: no state is kept.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/atlas_param.h"
#include "octex/status.h"

namespace octex {

struct PackOptions {
    /// Texels per unit of surface length (> 0), or 0: the largest density at
    /// which every chart fits one map of `size` texels (then `size` > 0).
    double texelsPerUnit = 0.0;
    /// The maps' edge in texels (> 2 · padding), or 0: the smallest edge, a
    /// multiple of 4, that holds every chart in one map at texelsPerUnit, up
    /// to maxSize; beyond it, maps of maxSize, as many as needed.
    uint32_t size = 0;
    /// The gutter's width in texels (see the top of this file).
    uint32_t padding = 2;
    /// The largest automatic edge.
    uint32_t maxSize = 8192;
};

/// One chart in the maps.
struct PackedChart {
    uint32_t map = 0;  ///< which map it is in
    /// Per chart vertex (ChartUv::uvs' order): its texel-space position.
    std::vector<std::array<double, 2>> texels;
    double rotationRadians = 0.0;  ///< the rotation applied to its UVs before the scale
    /// The bounding box of its footprint and gutter, in texels: {x0, y0, x1, y1} for [x0, x1) × [y0, y1).
    std::array<uint32_t, 4> box{{0, 0, 0, 0}};
    uint64_t footprintTexels = 0;  ///< texels in its footprint (without the gutter)
};

struct Packing {
    uint32_t size = 0;      ///< every map's edge in texels
    uint32_t mapCount = 0;  ///< >= 1 when there is a chart
    uint32_t padding = 0;   ///< the gutter's width the charts were packed with
    double texelsPerUnit = 0.0;
    std::vector<PackedChart> charts;  ///< one per Parameterization::charts, same order
    uint64_t footprintTexels = 0;     ///< over all charts
    /// footprintTexels / (mapCount · size²): the share of the maps' texels inside a chart.
    double utilization = 0.0;
};

/// The charts of `param` packed by the rules above.
/// InvalidArgument: no chart; a chart without a triangle, with a corner out
/// of range or a UV not finite; texelsPerUnit not finite or negative; both
/// texelsPerUnit and size 0; size not above 2 · padding; maxSize below 4;
/// size or maxSize above 65536; a chart larger than one map at the given
/// density (naming it and the size it needs); with texelsPerUnit 0, charts
/// too many to fit one map of `size` at any density.
Result<Packing> packCharts(const Parameterization& param, const PackOptions& options);

}  // namespace octex
