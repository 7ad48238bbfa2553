// Baking UV-mapped 2D maps into an octree texture (paper §5, DESIGN.md §7).
//
// Every triangle is rasterized into every cell at its depth it overlaps
// (rasterize.h: exact triangle–box test; one depth, or local depths:
// triangleDepths()); each cell takes the
// area-weighted average, in linear light, of its material's map over the part
// of the surface inside it, sampled bilinearly through the sampler's wrap
// modes at a spacing of half the finest map's texel, and the normal flags of
// the triangles in it. Deterministic for any thread count.
//
// Normal maps (BakeInput::normals): each sample's tangent-space texel becomes
// a texture-space unit normal in the surface's frame there (the interpolated
// vertex normal, or the triangle's where the mesh has none, and tangent;
// tangentToTextureNormal, normal_map.h), stored biased (biasNormal), so a
// cell's value is the biased average of the normals in it.
//
// Several textures of one model (bakeUvMapSet): one BakeInput per texture,
// of the same primitives, root cube and depths; one rasterization serves all.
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
    /// Normal maps: the material's normalTexture.scale (multiplies X and Y).
    /// A material without a normal map has scale 0 and offset (0.5, 0.5, 1):
    /// the surface's own normal.
    float normalScale = 1.0f;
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
    /// Normal maps: one texture-space tangent (xyz, handedness w) per vertex
    /// (GltfPrimitive::tangents); null or empty: normals only (the map's X and
    /// Y then have no direction: the sample is the surface's normal).
    const std::vector<std::array<float, 4>>* tangents = nullptr;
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
    OctreeLimits limits;                     ///< RasterOptions::limits (a set: the first input's)
    /// The maps are tangent-space normal maps (the layout: 3 data channels):
    /// see Normal maps at the top of this file.
    bool normals = false;
    /// The depth rule matches this input's texels this many levels deeper: a
    /// texel of its maps counts as 2^-texelDepthOffset of its edge
    /// (medianTexelSize, triangleDepths, so estimateLeaves). Normal maps:
    /// kNormalExtraDepth (DESIGN.md §7.2), others 0.
    int texelDepthOffset = 0;
};

/// How many levels deeper than its texels match a normal map is baked by
/// default (BakeInput::texelDepthOffset, `uv2oct --normal-extra-depth`).
/// Lighting shows a normal map's texel-scale detail directly, and the Smooth
/// look-up over cell averages of edge h passes a frequency f about as
/// sinc⁴(f·h) (the cell's box and the quadratic B-spline's sinc³): at the
/// texels' Nyquist frequency 1/(2t) that keeps 16% at h = t, 66% at t/2 and
/// 90% at t/4. Measured on the shared models: DESIGN.md §7.2.
inline constexpr int kNormalExtraDepth = 2;

/// The area-weighted median edge of a texel on the surface: per triangle with
/// a map, sqrt(area in texture space / (area in UV · width · height)) ·
/// 2^-texelDepthOffset, weighted by the triangle's area. 0 when no triangle
/// has a map with UV area.
double medianTexelSize(const BakeInput& input);
/// For several textures of one model: per triangle the finest texel of any
/// of the inputs' maps on it (the inputs have the same primitives).
double medianTexelSize(const std::vector<BakeInput>& inputs);

/// The depth whose cell edge for a model of largest extent `extent` is
/// nearest, in log2, to `texelSize` (ties go deeper), with the root cube of
/// RootCube::around at that depth; clamped to 1..kMaxDepth.
int depthMatchingTexels(double texelSize, double extent);

/// Local depths: the depth of each triangle of the input, in primitive and
/// triangle order, the depth whose cell edge in input.root is nearest, in
/// log2, to the edge of a texel of its own map on it (times
/// 2^-texelDepthOffset: normal maps are matched deeper; ties go deeper),
/// clamped to depth..localDepthLimit; `depth` for a triangle without a map or
/// without UV area. Empty when localDepthLimit <= depth (one depth).
std::vector<uint8_t> triangleDepths(const BakeInput& input);
/// For several textures of one model: per triangle the deepest of the
/// inputs' depths for it (the inputs share depth and localDepthLimit).
std::vector<uint8_t> triangleDepths(const std::vector<BakeInput>& inputs);

/// The depth of the tree a bake of `input` makes: the deepest of
/// triangleDepths(), or input.depth.
int deepestDepth(const BakeInput& input);
int deepestDepth(const std::vector<BakeInput>& inputs);

/// An estimate, made before any cell is allocated, of the leaves a bake of
/// `input` makes: the cells a surface crosses, Σ over triangles of (|nx| +
/// |ny| + |nz|) · area / cell², n the triangle's unit normal and the cell
/// that of its depth (triangleDepths()) in input.root (as cells shrink, a
/// plane crosses that many cells per unit of its area). Surface that folds
/// within a cell (detail smaller than a cell) makes the true count lower;
/// shallower triangles refined where deeper ones share their cells make it
/// higher.
double estimateLeaves(const BakeInput& input);
/// For several textures of one model: the leaves each of them has (they
/// share their cells), at the triangle depths of triangleDepths(inputs).
double estimateLeaves(const std::vector<BakeInput>& inputs);

/// Bakes the input. InvalidArgument for an inconsistent input (a material
/// index out of range, UVs missing or of the wrong count); the rasterizer's
/// errors otherwise. `report` receives the rasterizer's counts; `progress` is
/// RasterOptions::progress.
Result<Octree> bakeUvMaps(const BakeInput& input, RasterReport* report = nullptr,
                          std::function<void(uint64_t done, uint64_t total)> progress = {});

/// Bakes several textures of one model with one rasterization
/// (rasterizeSurfaces): one tree per input, in order, all with the same
/// cells, each triangle at the deepest of its depths over the inputs
/// (triangleDepths(inputs)). The samples per triangle are at least those of
/// each input baked alone (the UV set with the longest edges on the triangle
/// sets them, at half the finest texel of all maps), so one input alone gives
/// bakeUvMaps' bytes. InvalidArgument for no inputs, or inputs that differ in
/// their primitives' meshes or surfaces, root cube, depth or localDepthLimit;
/// as bakeUvMaps otherwise. The conflict report is the first input's.
/// `centroids`, when given, gets one point per leaf in leaf order
/// (Octree::leafValue's; the textures share their cells): the area-weighted
/// centroid of the surface in the leaf's cell, from this rasterization's
/// samples (the centroid rule is exact for a position), so the points
/// interpolateAverages() and mergeAdaptive() want cost no second pass.
Result<std::vector<Octree>> bakeUvMapSet(const std::vector<BakeInput>& inputs, RasterReport* report = nullptr,
                                         std::function<void(uint64_t done, uint64_t total)> progress = {},
                                         std::vector<std::array<double, 3>>* centroids = nullptr);

}  // namespace octex
