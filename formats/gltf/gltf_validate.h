// What octex checks in a glTF file before tinygltf parses it. Private to
// formats/gltf.
//
// tinygltf (libtinygltf 2.7) trusts too much: it recurses once per JSON
// nesting level (20,000 nested arrays overflow the stack), reads a negative
// index or offset, a string where a number belongs and an unknown enum value
// silently as a default, accepts any asset version and any required
// extension, and reads buffer and image files wherever their URIs point.
// validateGltf refuses all of these from the file's bytes, in one pass over
// the JSON, so tinygltf only ever sees files octex can read correctly.
#pragma once

#include <cstdint>
#include <vector>

#include "octex/status.h"

namespace octex::gltf_detail {

/// The deepest nesting of JSON arrays and objects a glTF may have (real
/// models nest fewer than 20 levels; extras may nest more, up to this).
inline constexpr int kMaxJsonNesting = 256;

/// The extensions octex implements, the only ones `extensionsRequired` may name.
inline constexpr const char* kImplementedExtensions[] = {"KHR_texture_transform", "KHR_mesh_quantization"};

/// Checks `file`, the bytes of a .gltf or (by its magic "glTF") a .glb.
/// InvalidData, one line naming the field as a path into the JSON
/// ("accessors[2].byteOffset: ..."), when:
///  - GLB: the header's version is not 2, its length disagrees with the file,
///    or the first chunk is not a JSON chunk inside the file;
///  - the JSON nests deeper than kMaxJsonNesting (strings and their escapes
///    respected), is not JSON, or its root is not an object;
///  - `asset.version` is not "2.x", or `asset.minVersion` is above "2.0";
///  - `extensionsRequired` names an extension not in kImplementedExtensions;
///  - an index (scene, node, mesh, accessor, material, ...), offset, length,
///    stride or count is not a whole number in range: indices and offsets
///    0..2^31-1, counts and lengths at least 1, byteStride 4..252;
///  - an enum (componentType, accessor type, primitive mode, sampler filters
///    and wraps, buffer view target) has a value glTF 2.0 does not define;
///  - a number (factors, camera parameters, texture transform) or a number
///    array (node matrix of 16, translation of 3, rotation of 4, scale of 3,
///    baseColorFactor of 4, emissiveFactor of 3) has another type or length;
///  - unless `allowOutsidePaths`: a buffer or image URI that, percent-decoded,
///    leaves the model's folder (gltf_uri.h: absolute, or climbing with
///    ".."); the message names the URI and says --allow-outside-paths
///    allows it. A decoded URI with a NUL byte is refused always.
/// Whether an index names an element that exists is left to the reader.
Status validateGltf(const std::vector<unsigned char>& file, bool allowOutsidePaths);

}  // namespace octex::gltf_detail
