// Points on a model's surface for the look-up benchmarks (bench/lookup_bench.cpp):
// spread uniformly by area, each with its texture-space position, the UV its
// baseColor map reads and its triangle's UV scale (for footprints), in the
// orders a benchmark visits them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "octex/gltf_read.h"

namespace octex::bench {

/// Points in one order: positions (texture space), the matching map UVs and
/// the UV units per texture-space unit of each point's triangle.
struct SurfacePoints {
    std::vector<std::array<double, 3>> xyz;
    std::vector<std::array<float, 2>> uv;  ///< glTF convention ((0,0) the image's top-left)
    /// sqrt(UV area / texture-space area) of the point's triangle (its UVs as
    /// the map reads them, texture transform applied): a footprint w units
    /// across on the surface spans about w * uvPerUnit in UV (isotropically).
    /// 0 where the triangle's UVs are degenerate.
    std::vector<float> uvPerUnit;

    size_t size() const { return xyz.size(); }
    /// The points in `order` (indices into these points).
    SurfacePoints permuted(const std::vector<uint32_t>& order) const;
};

/// `count` points uniformly distributed by area over the triangles of the
/// scene's primitives that have a baseColor map, with the UV that map reads
/// (its UV set and texture transform) and the triangle's UV scale. The same scene, count and seed give
/// the same points.
SurfacePoints sampleSurface(const GltfScene& scene, size_t count, uint64_t seed);

/// A permutation of 0..n-1 shuffled with `seed` (a fixed order for a seed).
std::vector<uint32_t> shuffledOrder(size_t n, uint64_t seed);

/// The order a scanline renderer visits the points in: projected orthographically
/// along `view` (image rows along the projection of `up`, top first) onto a
/// `resolution`² grid over the points' extent, by row, then column, then
/// distance along the view (nearest first). With `nearestOnly`, only the
/// nearest point of each pixel: what a renderer's primary rays see.
std::vector<uint32_t> scanlineOrder(const SurfacePoints& points, const std::array<double, 3>& view,
                                    const std::array<double, 3>& up, int resolution, bool nearestOnly);

}  // namespace octex::bench
