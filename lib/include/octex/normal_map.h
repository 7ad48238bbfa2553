// Normal textures (DESIGN.md §7.2): unit normals in texture space, stored
// biased in three data channels.
//
// A normal map in a 2D file is tangent-space: its RGB in [0,1] is 2·RGB − 1
// in the frame (tangent, bitangent, normal) of the UV layout it was baked
// against (glTF: bitangent = w · cross(normal, tangent)). An octree texture
// has no UV layout, so uv2oct turns every texel into a texture-space unit
// normal (tangentToTextureNormal) before averaging, and stores it biased:
// each component n as (n + 1) / 2, in a `data` layout of three channels. The
// bias is affine, so every filter (averages, mips, B-spline look-ups) of the
// stored values is the same filter of the vectors, and every tool that
// filters data textures filters normal textures correctly without knowing
// them; the consumer renormalises (unbiasNormal). The metadata's "normal"
// member (formats/oct/SPEC.md §4.4) says a texture is one.
#pragma once

#include <array>

namespace octex {

/// A texture-space unit normal from a tangent-space normal map texel: `rgb`
/// the map's texel in [0,1] (data, not sRGB), `scale` the material's
/// normalTexture.scale (multiplies X and Y), `normal` and `tangent` (xyz,
/// handedness w) the surface's frame there in texture space (need not be unit
/// or orthogonal: the tangent is made orthogonal to the normal). Falls back
/// to the normal where the tangent is parallel to it or not finite, and to
/// (0, 0, 1) where the normal is zero.
std::array<double, 3> tangentToTextureNormal(const float* rgb, double scale, const std::array<double, 3>& normal,
                                             const std::array<double, 4>& tangent);

/// A unit vector biased into [0,1]: (n + 1) / 2 per component.
std::array<float, 3> biasNormal(const std::array<double, 3>& n);

/// The inverse of biasNormal, renormalised: a unit vector from three filtered
/// biased values; (0, 0, 0) where they average out to (nearly) nothing
/// (length below 1e-6) or are not finite.
std::array<float, 3> unbiasNormal(const float* biased);

}  // namespace octex
