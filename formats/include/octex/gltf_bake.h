// From a loaded glTF scene to a bake job: decoded maps, materials, layout,
// root cube and depth for bakeUvMaps (lib/uv_bake.h). This is uv2oct's glue.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/status.h"
#include "octex/texture_parts.h"
#include "octex/uv_bake.h"

namespace octex {

const char* toString(GltfMapRole role);

/// A bake ready to run. It points into the GltfScene it was made from, which
/// must outlive it.
struct UvBakeJob {
    BakeInput input;
    std::vector<std::unique_ptr<DecodedMap>> maps;  ///< the distinct images used, decoded
    std::vector<std::string> mapNames;              ///< file name, or "image N (embedded)"
    double texelSize = 0.0;                         ///< medianTexelSize() of the input
    int matchedDepth = 0;                           ///< depthMatchingTexels() of it
    TextureParts parts;                             ///< the parts the scene was moved by
    /// The part of each surface number (BakePrimitive::surface: one per
    /// distinct part and material), "" without parts.
    std::vector<std::string> surfaceParts;
};

/// Decodes the maps of `role` that the scene's materials use, builds one
/// BakeMaterial per glTF material (plus the glTF default material for
/// primitives without one), and chooses the layout: baseColor RGB(A) sRGB
/// (alpha when a map has alpha or a factor's alpha is below 1), emissive RGB
/// sRGB, metallicRoughness RGB data, occlusion one data channel; u8 samples,
/// u16 when a map has 16-bit samples, f16 when one is float. `depth` 0 means
/// the depth matching the maps' texels (DESIGN.md §12). With `parts` other
/// than None, the primitives are grouped into parts, laid out kPartGapCells
/// finest cells apart (planParts) and the scene is moved into that texture
/// space (applyParts: positions and bounds change; the job's meshes point into
/// the scene). The root cube is RootCube::around the scene's bounds at the depth.
/// InvalidData: no material has a map of that role; an image is missing or
/// cannot be decoded (named with its material); a primitive lacks the UV set
/// its map needs. InvalidArgument: depth out of 0..kMaxDepth.
Result<std::unique_ptr<UvBakeJob>> prepareUvBake(GltfScene& scene, GltfMapRole role, int depth,
                                                 PartGrouping parts = PartGrouping::None);

}  // namespace octex
