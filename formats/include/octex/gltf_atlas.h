// Writing a glTF model with a new UV atlas (issue 15, oct2atlas's output):
// the source model kept whole (nodes, skins, animations, cameras, morph
// targets, every other map and attribute), each primitive's vertices split
// where the atlas has seams, a new TEXCOORD set carrying the atlas UVs, and
// one material map (the role the octree texture holds) pointing at the baked
// atlas maps.
//
// The adapter between octex's plain types and tinygltf: no tinygltf type
// appears here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/status.h"

namespace octex {

/// One primitive of a GltfScene (same index) with its atlas UVs. Each new
/// vertex is a copy of one of the primitive's vertices (every attribute and
/// morph target of the file copied) with an atlas UV.
struct AtlasPrimitiveUvs {
    /// Per new vertex: its vertex in the primitive (GltfPrimitive::mesh.positions' index).
    std::vector<uint32_t> sourceVertex;
    /// Per new vertex: its atlas UV (glTF convention: [0, 1], v = 0 at the top of the map).
    std::vector<std::array<float, 2>> uvs;
    /// Per triangle of GltfPrimitive::mesh.triangles (same order, same
    /// counter-clockwise corner order): its corners among the new vertices.
    std::vector<std::array<uint32_t, 3>> triangles;
    /// Per triangle: the atlas map it reads (index into the maps written).
    std::vector<uint32_t> triangleMap;
};

/// One baked atlas map, already encoded.
struct AtlasMapFile {
    std::vector<uint8_t> bytes;
    /// "image/png", "image/jpeg", or "image/x-exr": glTF core images are PNG
    /// or JPEG; an EXR is written as a file beside a .gltf with no mimeType,
    /// which the Khronos glTF-Validator passes with one warning
    /// (IMAGE_UNRECOGNIZED_FORMAT; with the mimeType, or inside a .glb, it is
    /// an error, TEXTURE_INVALID_IMAGE_MIME_TYPE), so a .glb refuses it.
    std::string mimeType;
};

/// Writes `scene`'s file again to `outPath` (.gltf, or .glb by its extension,
/// any case) with the atlas. An OBJ scene, or one with subdivided meshes, is
/// written from the scene as loaded instead (a node and mesh per primitive,
/// its geometry the refined surface where subdivided, its UV sets, the
/// materials with their factors and maps; nothing else of the file):
///  - every primitive written as TRIANGLES over its new vertices, in the file's
///    own winding (loadGltfScene reversed the triangles of mirrored nodes:
///    they are reversed back), split into one primitive per atlas map its
///    triangles read; its attributes (and morph targets) gathered by
///    sourceVertex, with TEXCOORD_k added, k its number of TEXCOORD sets;
///  - a mesh instanced by several nodes copied, one per instance (the atlas
///    differs per instance: each is laid out in texture space);
///  - the role's map of each primitive's material (a copy of the material
///    where primitives of it differ in k or in atlas map; the glTF default
///    material made explicit for primitives without one) set to the atlas map,
///    texCoord k, without KHR_texture_transform, its factor set to 1 (the
///    octree texture holds the factor already: GltfMapRole's factor in
///    prepareUvBake), sampled LINEAR_MIPMAP_LINEAR / LINEAR, CLAMP_TO_EDGE;
///  - the atlas maps as files beside a .gltf (NAME_atlas0.png, ...) or
///    inside a .glb; buffers of a .gltf in NAME.bin.
/// Every buffer of the source is copied into the output's one buffer (a .glb
/// holds only one) and the rebuilt primitives' data appended; then the
/// accessors and buffer data nothing refers to any more (the rebuilt
/// primitives' old vertex data) are dropped, unless the file uses an
/// extension that may refer to buffer views itself (gltf_compact.h). The source's image files
/// are copied into that buffer too (buffer views with their MIME type), so
/// the output is whole without the source's folder; data URIs stay.
/// Everything is written in a temporary folder beside `outPath` and renamed
/// into place (the .gltf or .glb last), so a failure leaves no partial output.
/// Errors, one line naming the file:
///  - InvalidArgument: primitives not one per scene primitive, a vertex or map
///    index out of range, a triangle count differing from the primitive's, a
///    triangle corner copying another vertex than the primitive's triangle
///    has there, a UV not finite, a map empty or of a MIME type other than
///    image/png, image/jpeg or image/x-exr, an EXR map for a .glb, an empty
///    or directory output path.
///  - InvalidData: the source file cannot be read again as it was loaded (by
///    the rules of loadGltfScene, GltfScene::allowOutsidePaths), or no longer
///    holds the primitives loaded from it; an image file of the source cannot
///    be read, or is neither PNG nor JPEG and has no mimeType.
///  - Io: a file cannot be created or written.
Status writeAtlasGltf(const GltfScene& scene, const std::vector<AtlasPrimitiveUvs>& primitives,
                      const std::vector<AtlasMapFile>& maps, GltfMapRole role, const std::string& outPath);

}  // namespace octex
