// Baking UV-mapped 2D maps into an octree texture (paper §5, DESIGN.md §7).
//
// Every triangle is rasterized into every cell at its depth it overlaps
// (rasterize.h: exact triangle–box test; one depth, or local depths:
// triangleDepths()); each cell takes the
// area-weighted average, in linear light, of its material's map over the part
// of the surface inside it, sampled bilinearly through the sampler's wrap
// modes at a spacing of half the finest map's texel, and the normal flags of
// the triangles in it. Deterministic for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "octex/mesh.h"
#include "octex/octree.h"
#include "octex/rasterize.h"
#include "octex/status.h"
#include "octex/texture_map.h"

namespace octex {

/// What a material contributes: `offset + scale · map(uv)` per RGBA channel,
/// in linear light, or `offset + scale` where it has no map. (baseColor:
/// scale = baseColorFactor; occlusion: scale = strength, offset = 1 − strength;
/// metallicRoughness: scale = (1, roughness, metallic, 1).)
struct BakeMaterial {
    const TextureMap* map = nullptr;
    WrapMode wrapS = WrapMode::Repeat, wrapT = WrapMode::Repeat;
    std::array<float, 4> scale{{1, 1, 1, 1}};
    std::array<float, 4> offset{{0, 0, 0, 0}};
};

/// uv' = (a·u + b·v + c, d·u + e·v + f): a texture transform as an affine map.
struct UvAffine {
    std::array<double, 6> m{{1, 0, 0, 0, 1, 0}};
    std::array<double, 2> apply(const std::array<double, 2>& uv) const {
        return {m[0] * uv[0] + m[1] * uv[1] + m[2], m[3] * uv[0] + m[4] * uv[1] + m[5]};
    }
};

/// One mesh with one material.
struct BakePrimitive {
    const TriangleMesh* mesh = nullptr;                      ///< positions in texture space
    const std::vector<std::array<float, 2>>* uvs = nullptr;  ///< the map's UV set; null without a map
    UvAffine uvTransform;
    int material = 0;  ///< index into BakeInput::materials
    /// Its surface for the conflict count (RasterReport::conflictArea): uv2oct
    /// numbers each distinct part and material.
    uint32_t surface = 0;
};

struct BakeInput {
    std::vector<BakePrimitive> primitives;
    std::vector<BakeMaterial> materials;
    ChannelLayout layout;  ///< stores the first `channels` of RGBA (1: R, 3: RGB, 4: RGBA)
    RootCube root;
    /// The depth of every triangle without local depths; the shallowest with them.
    int depth = 10;
    /// Local depths (DESIGN.md §7): above `depth`, each triangle is baked at
    /// the depth its own texels match, between `depth` and this
    /// (triangleDepths()). At or below `depth` (the default 0): one depth.
    int localDepthLimit = 0;
    double conflictTolerance = 1.0 / 255.0;  ///< RasterOptions::conflictTolerance
};

/// The area-weighted median edge of a texel on the surface: per triangle with
/// a map, sqrt(area in texture space / (area in UV · width · height)), weighted
/// by the triangle's area. 0 when no triangle has a map with UV area.
double medianTexelSize(const BakeInput& input);

/// The depth whose cell edge for a model of largest extent `extent` is
/// nearest, in log2, to `texelSize` (ties go deeper), with the root cube of
/// RootCube::around at that depth; clamped to 1..kMaxDepth.
int depthMatchingTexels(double texelSize, double extent);

/// Local depths: the depth of each triangle of the input, in primitive and
/// triangle order, the depth whose cell edge in input.root is nearest, in
/// log2, to the edge of a texel of its own map on it (ties go deeper),
/// clamped to depth..localDepthLimit; `depth` for a triangle without a map or
/// without UV area. Empty when localDepthLimit <= depth (one depth).
std::vector<uint8_t> triangleDepths(const BakeInput& input);

/// The depth of the tree a bake of `input` makes: the deepest of
/// triangleDepths(), or input.depth.
int deepestDepth(const BakeInput& input);

/// An estimate, made before any cell is allocated, of the leaves a bake of
/// `input` makes: the cells a surface crosses, Σ over triangles of (|nx| +
/// |ny| + |nz|) · area / cell², n the triangle's unit normal and the cell
/// that of its depth (triangleDepths()) in input.root (as cells shrink, a
/// plane crosses that many cells per unit of its area). Surface that folds
/// within a cell (detail smaller than a cell) makes the true count lower;
/// shallower triangles refined where deeper ones share their cells make it
/// higher.
double estimateLeaves(const BakeInput& input);

/// Bakes the input. InvalidArgument for an inconsistent input (a material
/// index out of range, UVs missing or of the wrong count); the rasterizer's
/// errors otherwise. `report` receives the rasterizer's counts; `progress` is
/// RasterOptions::progress.
Result<Octree> bakeUvMaps(const BakeInput& input, RasterReport* report = nullptr,
                          std::function<void(uint64_t done, uint64_t total)> progress = {});

}  // namespace octex
