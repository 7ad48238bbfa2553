// A UV atlas of a triangle mesh in one call (issue 15, DESIGN.md §8): the
// charts (atlas_charts.h), their maps (atlas_param.h) and their packing
// (atlas_pack.h), with the figures oct2atlas reports. The bake that fills
// the maps from an octree texture is atlas_bake.h.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/atlas_charts.h"
#include "octex/atlas_pack.h"
#include "octex/atlas_param.h"
#include "octex/status.h"

namespace octex {

struct AtlasOptions {
    ChartOptions charts;
    ParamOptions param;
    PackOptions pack;
};

/// A mesh's atlas: each step's result, the later ones indexing the earlier.
struct Atlas {
    ChartSegmentation segmentation;
    Parameterization param;
    Packing packing;
    /// Per input triangle: its place in its chart (param.charts[param.chartOf[t]].triangles[k] == t), or -1.
    std::vector<int32_t> cornerOf;
    double seconds[3] = {0.0, 0.0, 0.0};  ///< of the charts, the maps and the packing
};

/// The atlas of `triangles` over `positions`: segmentCharts, then
/// parameterizeCharts, then packCharts, with their errors.
Result<Atlas> makeAtlas(const std::vector<std::array<float, 3>>& positions,
                        const std::vector<std::array<uint32_t, 3>>& triangles, const AtlasOptions& options);

/// How evenly the atlas spreads its texels over the surface: per chart
/// triangle, its texel density relative to the packing's (the square root of
/// its UV area over its surface area; 1 where the map keeps areas), as the
/// area-weighted 5th and 95th percentiles and the extremes.
struct TexelDensitySpread {
    double p5 = 1.0, p95 = 1.0, min = 1.0, max = 1.0;
};
TexelDensitySpread texelDensitySpread(const Atlas& atlas);

}  // namespace octex
