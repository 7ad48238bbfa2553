// Reading a glTF 2.0 model into texture space (DESIGN.md §1), for uv2oct,
// optionally posed at a time of its animations (for oct-render), with its cameras.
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
#include "octex/subdivision.h"

namespace octex {

/// glTF sampler wrap modes (the glTF / OpenGL enum values).
inline constexpr int kGltfWrapRepeat = 10497;  ///< the glTF default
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
    std::string mimeType;         ///< as the file says ("image/png", ...); may be empty for a file URI
    int texCoord = 0;             ///< the TextureInfo's texCoord (see uvSet())
    int wrapS = kGltfWrapRepeat;  ///< the sampler's wrap modes (REPEAT when no sampler)
    int wrapT = kGltfWrapRepeat;
    std::optional<GltfTextureTransform> transform;  ///< KHR_texture_transform, when present

    /// The UV set the map reads: the transform's texCoord override, else texCoord.
    int uvSet() const { return transform && transform->texCoord ? *transform->texCoord : texCoord; }
};

/// The material roles uv2oct knows.
enum class GltfMapRole { BaseColor, Emissive, MetallicRoughness, Occlusion, Normal };

/// The maps and factors of one glTF material (pbrMetallicRoughness only).
/// Factors are the file's values (glTF defaults when absent).
struct GltfMaterial {
    std::string name;
    std::optional<GltfTextureRef> baseColor;          ///< sRGB
    std::optional<GltfTextureRef> emissive;           ///< sRGB
    std::optional<GltfTextureRef> metallicRoughness;  ///< data (G roughness, B metallic)
    std::optional<GltfTextureRef> occlusion;          ///< data (R)
    /// Tangent-space normals (RGB ↦ 2·RGB − 1: X along the tangent, Y along
    /// the bitangent, Z along the normal; glTF's convention, data).
    std::optional<GltfTextureRef> normal;
    std::array<double, 4> baseColorFactor{{1.0, 1.0, 1.0, 1.0}};
    std::array<double, 3> emissiveFactor{{0.0, 0.0, 0.0}};
    double metallicFactor = 1.0;
    double roughnessFactor = 1.0;
    double occlusionStrength = 1.0;
    double normalScale = 1.0;  ///< normalTexture.scale: multiplies the map's X and Y
    bool doubleSided = false;

    /// The map of that role, or nullptr.
    const GltfTextureRef* map(GltfMapRole role) const;
};

/// Which meshes are subdivided on loading (DESIGN.md §9), and how.
struct SubdivisionRequest {
    /// Every mesh by this scheme (the tools' --subdiv); when unset, a glTF
    /// mesh whose extras hold {"octex": {"subdivision": "catmull-clark" or
    /// "loop"}} by that one, and no other.
    std::optional<SubdivisionScheme> scheme;
    int level = 2;       ///< --subdiv-level: uniform refinement levels
    bool limit = false;  ///< --limit: the refined vertices on the limit surface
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
    /// One per vertex when the file has TANGENT or the material has a normal
    /// map, else empty: the texture-space unit tangent (xyz) and handedness w
    /// (±1), the bitangent being w · cross(normal, tangent) (glTF). From
    /// TANGENT, the xyz through the node's (or skin's) linear part, made
    /// orthogonal to the normal and renormalised, and w negated under a
    /// mirroring transform; otherwise generated from the normal map's UV set
    /// (generateTangents(), gltf_tangents.h).
    std::vector<std::array<float, 4>> tangents;
    int material = -1;        ///< index into GltfScene::materials, -1 for none
    int meshIndex = -1;       ///< the glTF mesh
    int primitiveIndex = -1;  ///< the primitive within that mesh
    int node = -1;            ///< the node instancing it
    std::string meshName;     ///< the glTF mesh's name (may be empty)
    std::string nodeName;     ///< the instancing node's name (may be empty)
    /// Only when loaded with GltfLoadOptions::poseSeconds: the scene posed at
    /// that time, one per vertex in mesh.positions' order (mesh.triangles index
    /// them too); posedNormals unit length, empty when the file has no normals.
    /// Empty otherwise.
    std::vector<std::array<float, 3>> posedPositions;
    std::vector<std::array<float, 3>> posedNormals;
};

/// A camera of the file, placed by the node that references it (glTF 2.0
/// §3.10: it looks down its node's local -Z with +Y up).
struct GltfCamera {
    std::string name;          ///< the camera's name, else its node's name (may be empty)
    int index = -1;            ///< the glTF camera index
    int node = -1;             ///< the node that references it
    bool perspective = true;   ///< false: orthographic
    double yfov = 0.0;         ///< perspective: vertical field of view, radians
    double aspectRatio = 0.0;  ///< perspective: width / height, 0 when the file has none
    double znear = 0.0;
    double zfar = 0.0;  ///< 0 for an infinite perspective projection (absent in the file)
    double xmag = 0.0;  ///< orthographic: half the view's width and height, world units
    double ymag = 0.0;
    /// In the scene as loaded (posed when GltfLoadOptions::poseSeconds is
    /// set): the node's world origin, its -Z and +Y axes (unit length; up made
    /// orthogonal to forward).
    std::array<double, 3> position{{0.0, 0.0, 0.0}};
    std::array<double, 3> forward{{0.0, 0.0, -1.0}};
    std::array<double, 3> up{{0.0, 1.0, 0.0}};
};

/// A glTF model in texture space.
struct GltfScene {
    /// Every triangle primitive of every mesh instance reached from the scene,
    /// in depth-first node order (children in file order), then primitive order.
    std::vector<GltfPrimitive> primitives;
    std::vector<GltfMaterial> materials;  ///< every material of the file, by glTF index
    std::string path;                     ///< the file loaded
    /// As loaded (GltfLoadOptions::allowOutsidePaths): writeAtlasGltf reads
    /// the file again by the same rule.
    bool allowOutsidePaths = false;
    /// Every file the load read or references, each once: `path` first, then
    /// the external buffers read, then every image file the model names
    /// (whether a material uses it or not, read or not), as resolved paths
    /// (the model's folder joined with the percent-decoded URI). Data URIs
    /// and .glb buffers are no files. For refusing an output that would
    /// overwrite an input.
    std::vector<std::string> files;
    Aabb bounds;  ///< of all primitives' positions (as stored, float)
    /// The file's format: "gltf" (.gltf or .glb) or "obj".
    std::string format = "gltf";
    /// The primitives refined as subdivision surfaces, and the request they
    /// were refined by (GltfLoadOptions::subdivision).
    uint64_t subdividedPrimitives = 0;
    SubdivisionRequest subdivision;
    /// Primitives not loaded: modes POINTS / LINES / LINE_LOOP / LINE_STRIP, or
    /// a triangle primitive with fewer than three vertices.
    uint64_t skippedPrimitives = 0;
    /// 16 lowercase hex digits: XXH3-64 (seed 0) over, for each primitive in
    /// order, its vertex count and triangle count (uint64 little-endian), then
    /// every position's x, y, z as the IEEE float64 bits (little-endian) of the
    /// stored float32 values, then every triangle's three indices (uint32
    /// little-endian). The same rest mesh gives the same fingerprint.
    std::string meshFingerprint;

    /// The cameras of the nodes reached from the scene, in the primitives'
    /// node order (a camera referenced by two nodes appears twice).
    std::vector<GltfCamera> cameras;
    /// Only when posed (GltfLoadOptions::poseSeconds): the latest keyframe
    /// time of all animations (0 when none), and whether the requested time
    /// lay outside [0, animationSeconds] and was clamped into it.
    double animationSeconds = 0.0;
    bool poseClamped = false;
    /// Of all posedPositions when posed; equal to bounds otherwise.
    Aabb posedBounds;

    uint64_t triangleCount() const;
};

/// How loadGltfScene loads.
struct GltfLoadOptions {
    /// Also pose the default scene at this time, in seconds: every animation
    /// evaluated there (times outside [0, GltfScene::animationSeconds] are
    /// clamped and poseClamped set; morph target weights are not applied),
    /// then the world matrices, then skinning with the posed joints by the
    /// rest pose's formula (or the posed node world matrix for an unskinned
    /// mesh). Texture-space positions (mesh.positions) are unchanged.
    std::optional<double> poseSeconds;
    /// Read buffer and image files outside the model's folder too: URIs that
    /// are absolute or climb out with ".." (also percent-encoded, "%2e%2e/").
    /// Off by default, as a farm converting untrusted assets needs (the
    /// tools' --allow-outside-paths turns it on).
    bool allowOutsidePaths = false;
    /// Meshes subdivided: each welded into a cage (vertices of equal rest
    /// position joined, its UV sets face-varying) and refined (refineCage,
    /// subdivision.h). The primitive then holds the refined triangles, the
    /// hull points as its rest positions (texture space: one colour for one
    /// hull point at every level) and the refined surface, posed when posing,
    /// as posedPositions; the hull's smooth normals, tangents generated where
    /// the material has a normal map (the renderer carries texture-space
    /// normals onto the refined surface triangle by triangle), no posed
    /// normals.
    SubdivisionRequest subdivision;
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
/// vertex with zero weight sum takes the node's world matrix. Tangents
/// (GltfPrimitive::tangents) follow the positions' matrices; a primitive
/// without TANGENT whose material has a normal map gets generated ones.
///
/// Before tinygltf parses anything, the file is checked in one pass
/// (formats/gltf/gltf_validate.h): JSON nesting at most 256 levels, asset
/// version 2.x (minVersion at most 2.0), GLB container version 2, no required
/// extension but KHR_texture_transform and KHR_mesh_quantization, every index,
/// offset, count, stride and enum value of a type and range glTF 2.0 allows,
/// numbers and number arrays (node matrix of 16, TRS of 3/4/3, factors) where
/// they belong, and buffer and image URIs inside the model's folder (see
/// GltfLoadOptions::allowOutsidePaths). Buffers and images are read only
/// from the model's folder (never the current directory) and only when they
/// are regular files. Vertex attributes must have the formats glTF allows
/// (POSITION and NORMAL FLOAT VEC3, TANGENT FLOAT VEC4, TEXCOORD_n FLOAT or
/// normalized unsigned byte/short VEC2, JOINTS_0 / WEIGHTS_0 as glTF says, and what
/// KHR_mesh_quantization adds when the file uses it); accessor counts are
/// checked against their bytes before anything is allocated.
///
/// Errors, each one line, starting with `path: ` and naming the thing:
///  - Io: the file cannot be opened or read, or is a directory.
///  - InvalidData: the file, a buffer or an image file is not a regular file
///    (a device, FIFO or socket); not JSON, or any check above failing (the
///    message names the field, "accessors[2].byteOffset: ..."); malformed
///    glTF, a buffer that cannot be loaded (missing or truncated .bin), an
///    accessor outside its buffer view or a view outside its buffer, an index
///    out of range, an attribute of the wrong format, a NaN or infinite
///    position, tangent or joint weight, a zero-length tangent ("mesh 0
///    primitive 1: TANGENT of vertex 7 has zero length"), a primitive missing the TEXCOORD_n its
///    material's maps need, or no triangles at all ("no triangles").
Result<GltfScene> loadGltfScene(const std::string& path);

/// loadGltfScene(path), and with options.poseSeconds the posed scene too
/// (GltfLoadOptions). Further errors, one line:
///  - InvalidArgument: poseSeconds is not finite.
///  - InvalidData (only when posing): malformed animation data, naming
///    "animation N 'name' channel C": a sampler or target node that does not
///    exist, a target node with a matrix, an unknown interpolation, key times
///    not finite or not strictly increasing, output count or type not matching
///    the keys, a NaN or infinite value; a posed position that is not finite.
Result<GltfScene> loadGltfScene(const std::string& path, const GltfLoadOptions& options);

}  // namespace octex
