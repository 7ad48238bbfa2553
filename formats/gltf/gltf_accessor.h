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
Result<Values> readAccessor(const tinygltf::Model& model, int index, const std::string& context);

}  // namespace octex::gltf_detail
