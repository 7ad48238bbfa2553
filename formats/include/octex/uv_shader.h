// Shading hits with a glTF model's own 2D maps, for `oct-render --uv`: the
// path a renderer takes today, to compare an octree texture with pixel for pixel.
#pragma once

#include <memory>

#include "octex/gltf_read.h"
#include "octex/render.h"
#include "octex/status.h"

namespace octex {

/// A shader reading each primitive's `role` map through its UVs with
/// OpenImageIO's TextureSystem: bilinear, no MIP mapping (as the octree's point
/// look-up), the sampler's wrap modes and KHR_texture_transform, decoded to
/// linear after filtering (sRGB maps) and multiplied by the material's factor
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

}  // namespace octex
