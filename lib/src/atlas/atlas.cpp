// A mesh's atlas in one call, and its texel density spread (atlas.h).
#include "octex/atlas.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace octex {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Result<Atlas> makeAtlas(const std::vector<std::array<float, 3>>& positions,
                        const std::vector<std::array<uint32_t, 3>>& triangles, const AtlasOptions& options) {
    Atlas atlas;
    auto start = std::chrono::steady_clock::now();
    OCTEX_ASSIGN_OR_RETURN(atlas.segmentation, segmentCharts(positions, triangles, options.charts));
    atlas.seconds[0] = secondsSince(start);
    start = std::chrono::steady_clock::now();
    OCTEX_ASSIGN_OR_RETURN(atlas.param, parameterizeCharts(atlas.segmentation, options.param));
    atlas.seconds[1] = secondsSince(start);
    start = std::chrono::steady_clock::now();
    OCTEX_ASSIGN_OR_RETURN(atlas.packing, packCharts(atlas.param, options.pack));
    atlas.seconds[2] = secondsSince(start);
    atlas.cornerOf.assign(triangles.size(), -1);
    for (const ChartUv& chart : atlas.param.charts)
        for (size_t k = 0; k < chart.triangles.size(); ++k) atlas.cornerOf[chart.triangles[k]] = int32_t(k);
    return atlas;
}

TexelDensitySpread texelDensitySpread(const Atlas& atlas) {
    std::vector<std::pair<double, double>> densities;  // (relative density, surface area)
    double total = 0.0;
    for (const ChartUv& chart : atlas.param.charts)
        for (size_t k = 0; k < chart.triangles.size(); ++k) {
            const auto& corners = chart.corners[k];
            std::array<Vec3d, 3> p;
            for (int i = 0; i < 3; ++i)
                p[size_t(i)] = atlas.segmentation.weldedPositions[chart.vertices[corners[size_t(i)]]];
            const double surface = triangleArea(p[0], p[1], p[2]);
            const double uv = 0.5 * signedUvArea(chart.uvs[corners[0]], chart.uvs[corners[1]], chart.uvs[corners[2]]);
            if (!(surface > 0.0) || !(uv > 0.0)) continue;
            densities.push_back({std::sqrt(uv / surface), surface});
            total += surface;
        }
    TexelDensitySpread spread;
    if (densities.empty()) return spread;
    std::sort(densities.begin(), densities.end());
    spread.min = densities.front().first;
    spread.max = densities.back().first;
    double below = 0.0;
    bool p5 = false;
    for (const auto& [density, area] : densities) {
        below += area;
        if (!p5 && below >= 0.05 * total) spread.p5 = density, p5 = true;
        if (below >= 0.95 * total) {
            spread.p95 = density;
            break;
        }
    }
    return spread;
}

}  // namespace octex
