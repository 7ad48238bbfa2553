// Reading glTF accessors as doubles, every byte bounds-checked. Private to formats/gltf.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "octex/status.h"

namespace tinygltf {
class Model;
}

namespace octex::gltf_detail {

/// An accessor's values, `components` per element, flattened.
struct Values {
    std::vector<double> data;
    size_t count = 0;
    int components = 0;
    double at(size_t i, int c) const { return data[i * static_cast<size_t>(components) + static_cast<size_t>(c)]; }
};

/// Accessor `index` of `model`, sparse substitution applied, normalized
/// integers mapped to [0, 1] / [-1, 1]. InvalidData naming
/// `context + "accessor N"` when it does not exist or lies outside its buffers.
/// Every count is checked against the bytes that back it before anything is
/// allocated: a view's elements (and sparse indices and values) must lie
/// inside their views; an accessor without a buffer view (all zeros, or only
/// its sparse values) may not have more elements than the file's buffers have
/// bytes in total (count * element size <= the bytes of all buffers), so a
/// small file cannot make the reader allocate much more than its own size.
Result<Values> readAccessor(const tinygltf::Model& model, int index, const std::string& context);

/// An accessor's elements as stored (component type and normalization
/// kept), `elementSize` bytes each, tightly packed.
struct Elements {
    std::vector<unsigned char> bytes;
    size_t count = 0;
    size_t elementSize = 0;
};

/// Accessor `index`'s elements as stored, sparse substitution applied, with
/// readAccessor's checks and errors.
Result<Elements> readAccessorElements(const tinygltf::Model& model, int index, const std::string& context);

/// The component of type `componentType` (a glTF component type enum) at
/// `p`, as stored: a normalized integer is not mapped.
double storedComponent(const unsigned char* p, int componentType);

/// Checks that accessor `index`, read as the vertex attribute `semantic`, has
/// a format glTF 2.0 allows for it (octex reads POSITION, NORMAL, TANGENT,
/// TEXCOORD_n, JOINTS_0, WEIGHTS_0; others pass):
///  - POSITION VEC3 FLOAT; NORMAL VEC3 FLOAT; TANGENT VEC4 FLOAT;
///  - TEXCOORD_n VEC2 FLOAT, normalized UNSIGNED_BYTE or UNSIGNED_SHORT;
///  - JOINTS_0 VEC4 UNSIGNED_BYTE or UNSIGNED_SHORT;
///  - WEIGHTS_0 VEC4 FLOAT, normalized UNSIGNED_BYTE or UNSIGNED_SHORT;
///  - with `meshQuantization` (the file uses KHR_mesh_quantization), also
///    what that extension allows: POSITION and TEXCOORD_n as BYTE,
///    UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT (normalized or not), NORMAL and
///    TANGENT as normalized BYTE or SHORT.
/// InvalidData naming `context + semantic` and the accessor otherwise.
Status checkAttributeFormat(const tinygltf::Model& model, int index, const std::string& semantic, bool meshQuantization,
                            const std::string& context);

}  // namespace octex::gltf_detail
