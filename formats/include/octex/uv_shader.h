// Shading hits with a glTF model's own 2D maps, for `oct-render --uv`: the
// path a renderer takes today, to compare an octree texture with pixel for
// pixel. The colour of a role's maps (makeUvShader), and the shading normals
// of its normal maps (makeUvNormalShader).
#pragma once

#include <memory>

#include "octex/gltf_read.h"
#include "octex/render.h"
#include "octex/status.h"

namespace octex {

/// A shader reading each primitive's `role` map through its UVs with
/// OpenImageIO's TextureSystem: bilinear in linear light (the four texels
/// around the UV read through the sampler's wrap modes, decoded from sRGB
/// before they are blended, as a GPU filters an sRGB texture and as uv2oct
/// reads the maps), no MIP mapping (as the octree's point look-up),
/// KHR_texture_transform, and multiplied by the material's factor
/// (baseColorFactor / emissiveFactor). Render mesh m must be scene.primitives[m]
/// (same vertices). A primitive without the map shades with the factor alone.
/// The scene must outlive the shader: a map embedded in the file (a data URI
/// or a .glb buffer view) is read from its GltfTextureRef::encodedBytes, and
/// renders the same as that map as a file. Each map is checked to decode
/// first (checkTextureMap, image_io.h), so a bad map is refused as uv2oct
/// refuses it. Errors, one line naming the map file (or "MODEL: image N
/// (embedded)"):
///  - InvalidData: a missing map file, one that is not a regular file, or
///    one that cannot be decoded (truncated, corrupt, not an image).
///  - Io: a map file that cannot be opened or is a directory.
Result<std::unique_ptr<SurfaceShader>> makeUvShader(const GltfScene& scene, GltfMapRole role = GltfMapRole::BaseColor);

/// Shading normals from each primitive's own normal map (GltfMaterial::
/// normal), for `oct-render --uv --shading lambert`: the map read as
/// makeUvShader() reads a map (bilinear, no MIP mapping, the sampler's wrap
/// modes and KHR_texture_transform; data, not decoded from sRGB), and its
/// texel turned into a texture-space normal by tangentToTextureNormal()
/// (normal_map.h) with the material's normalScale, in the frame of the hit:
///  - the normal: the rest mesh's vertex normals interpolated with the hit's
///    barycentrics, or the rest triangle's geometric normal (counter-clockwise
///    front) where the mesh has none;
///  - the tangent: GltfPrimitive::tangents' xyz interpolated likewise, the
///    handedness w that of the majority of the triangle's three corners.
/// A primitive without a normal map (or without its UV set) or without
/// tangents has no normal (the renderer lights it with the geometric normal).
/// The scene must outlive the shader; the maps' errors are makeUvShader()'s.
Result<std::unique_ptr<NormalShader>> makeUvNormalShader(const GltfScene& scene);

}  // namespace octex
