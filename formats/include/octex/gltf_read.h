// Reading a glTF 2.0 model into texture space (DESIGN.md §1), for uv2oct.
//
// The adapter between tinygltf and octex's plain mesh types: no tinygltf type
// appears here. Images are not decoded: a texture reference names the image
// file (or carries the encoded bytes of an embedded image) and the caller
// decodes it with readImage / OpenImageIO.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "octex/mesh.h"
#include "octex/status.h"

namespace octex {

/// glTF sampler wrap modes (the glTF / OpenGL enum values).
inline constexpr int kGltfWrapRepeat = 10497;          ///< the glTF default
inline constexpr int kGltfWrapClampToEdge = 33071;
inline constexpr int kGltfWrapMirroredRepeat = 33648;

/// The KHR_texture_transform extension of one texture reference, as written in
/// the file: uv' = T(offset) * R(rotation) * S(scale) * uv, where
/// R(a) = [[cos a, sin a], [-sin a, cos a]] (the extension's definition).
struct GltfTextureTransform {
    std::array<double, 2> offset{{0.0, 0.0}};
    double rotation = 0.0;  ///< radians
    std::array<double, 2> scale{{1.0, 1.0}};
    /// The extension's texCoord, which overrides GltfTextureRef::texCoord when present.
    std::optional<int> texCoord;

    /// The transform applied to a UV (glTF convention).
    std::array<double, 2> apply(const std::array<double, 2>& uv) const;
};

/// One material map: which image, which UV set, how it wraps.
struct GltfTextureRef {
    int texture = -1;  ///< the glTF texture index
    int image = -1;    ///< the glTF image index (the texture's source)
    /// The image file, resolved relative to the glTF file's directory (URI
    /// percent-decoded). Empty for an embedded image (data URI or .glb buffer
    /// view): then encodedBytes holds the encoded file (PNG, JPEG, ...) and
    /// mimeType says what it is. The file is not checked for existence here.
    std::string imagePath;
    std::vector<uint8_t> encodedBytes;
    std::string mimeType;  ///< as the file says ("image/png", ...); may be empty for a file URI
    int texCoord = 0;      ///< the TextureInfo's texCoord (see uvSet())
    int wrapS = kGltfWrapRepeat;  ///< the sampler's wrap modes (REPEAT when no sampler)
    int wrapT = kGltfWrapRepeat;
    std::optional<GltfTextureTransform> transform;  ///< KHR_texture_transform, when present

    /// The UV set the map reads: the transform's texCoord override, else texCoord.
    int uvSet() const { return transform && transform->texCoord ? *transform->texCoord : texCoord; }
};

/// The material roles uv2oct knows.
enum class GltfMapRole { BaseColor, Emissive, MetallicRoughness, Occlusion };

/// The maps and factors of one glTF material (pbrMetallicRoughness only).
/// Factors are the file's values (glTF defaults when absent).
struct GltfMaterial {
    std::string name;
    std::optional<GltfTextureRef> baseColor;          ///< sRGB
    std::optional<GltfTextureRef> emissive;           ///< sRGB
    std::optional<GltfTextureRef> metallicRoughness;  ///< data (G roughness, B metallic)
    std::optional<GltfTextureRef> occlusion;          ///< data (R)
    std::array<double, 4> baseColorFactor{{1.0, 1.0, 1.0, 1.0}};
    std::array<double, 3> emissiveFactor{{0.0, 0.0, 0.0}};
    double metallicFactor = 1.0;
    double roughnessFactor = 1.0;
    double occlusionStrength = 1.0;
    bool doubleSided = false;

    /// The map of that role, or nullptr.
    const GltfTextureRef* map(GltfMapRole role) const;
};

/// One triangle primitive in texture space.
struct GltfPrimitive {
    /// positions (texture space), normals (texture space, unit length; empty
    /// when the file has none), triangles (counter-clockwise seen from the
    /// front, also under mirroring transforms). `mesh.uvs` is left empty: the
    /// UVs are in uvSets.
    TriangleMesh mesh;
    /// uvSets[n] holds TEXCOORD_n (one entry per position, glTF convention,
    /// normalized integer UVs converted to [0, 1]); sets are consecutive from 0.
    std::vector<std::vector<std::array<float, 2>>> uvSets;
    int material = -1;  ///< index into GltfScene::materials, -1 for none
    int meshIndex = -1;       ///< the glTF mesh
    int primitiveIndex = -1;  ///< the primitive within that mesh
    int node = -1;            ///< the node instancing it
};

/// A glTF model in texture space.
struct GltfScene {
    /// Every triangle primitive of every mesh instance reached from the scene,
    /// in depth-first node order (children in file order), then primitive order.
    std::vector<GltfPrimitive> primitives;
    std::vector<GltfMaterial> materials;  ///< every material of the file, by glTF index
    std::string path;                     ///< the file loaded
    Aabb bounds;                          ///< of all primitives' positions (as stored, float)
    /// Primitives not loaded: modes POINTS / LINES / LINE_LOOP / LINE_STRIP, or
    /// a triangle primitive with fewer than three vertices.
    uint64_t skippedPrimitives = 0;
    /// 16 lowercase hex digits: XXH3-64 (seed 0) over, for each primitive in
    /// order, its vertex count and triangle count (uint64 little-endian), then
    /// every position's x, y, z as the IEEE float64 bits (little-endian) of the
    /// stored float32 values, then every triangle's three indices (uint32
    /// little-endian). The same rest mesh gives the same fingerprint.
    std::string meshFingerprint;

    uint64_t triangleCount() const;
};

/// Loads `path` (.gltf, or .glb: recognised by its magic bytes) into texture
/// space (DESIGN.md §1): the default scene (scene 0 when none is set, every
/// root node when the file has no scene). Buffers may be external files,
/// data URIs or the .glb binary chunk.
///
/// Geometry: TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives, indexed or
/// not, become triangle lists; other modes are skipped and counted. Positions
/// are transformed by the node's world matrix (TRS or matrix) in double
/// precision; normals by its inverse transpose (renormalised). A node whose
/// world matrix has a negative determinant has its triangles' winding reversed
/// so they stay counter-clockwise seen from outside. A mesh on a node with a
/// skin is skinned at the rest pose: each vertex = sum_i w_i * (world(joint_i)
/// * inverseBind_i) * v with JOINTS_0 / WEIGHTS_0 (the skinned node's own
/// transform is ignored, as glTF says); weights are normalised to sum 1, and a
/// vertex with zero weight sum takes the node's world matrix.
///
/// Errors, each one line, starting with `path: ` and naming the thing:
///  - Io: the file cannot be opened or read.
///  - InvalidData: not JSON, malformed glTF, a buffer that cannot be loaded
///    (missing or truncated .bin), an accessor outside its buffer view or a view
///    outside its buffer, an index out of range, a NaN or infinite position, a
///    primitive missing the TEXCOORD_n its material's maps need, or no triangles
///    at all ("no triangles").
Result<GltfScene> loadGltfScene(const std::string& path);

}  // namespace octex
