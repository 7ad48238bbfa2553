// The triangles of a glTF triangle primitive, as the file winds them.
// Private to formats/gltf.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "octex/status.h"

namespace tinygltf {
class Model;
struct Primitive;
}  // namespace tinygltf

namespace octex::gltf_detail {

/// Triangles as three vertex indices each.
using TriangleList = std::vector<std::array<uint32_t, 3>>;

/// The triangle list of `prim` (mode TRIANGLES, TRIANGLE_STRIP or
/// TRIANGLE_FAN, the caller checks), indexed or not, over its `vertexCount`
/// vertices, in the file's order and winding: a strip's odd triangles with
/// their first two corners swapped, a fan's triangles (i + 1, i + 2, 0), and
/// strip or fan triangles with a repeated corner (restarts) skipped. May be
/// empty. InvalidData naming `context`: indices that are not unsigned integer
/// scalars, or an index past the vertices.
Result<TriangleList> fileTriangles(const tinygltf::Model& model, const tinygltf::Primitive& prim, size_t vertexCount,
                                   const std::string& context);

}  // namespace octex::gltf_detail
