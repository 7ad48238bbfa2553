// Dropping the accessors and buffer data nothing in a glTF model refers to
// any more (oct2atlas's output: the primitives it rebuilt leave their old
// vertex data behind). Private to formats/gltf.
#pragma once

#include <tiny_gltf.h>

namespace octex::gltf_detail {

/// Removes every accessor no primitive (attributes, indices, morph targets),
/// skin or animation sampler refers to, then every buffer view no kept
/// accessor (or its sparse parts) or image refers to, and rebuilds the one
/// buffer from the kept views (each at a multiple of 4 bytes), every index
/// renumbered. Left alone (false) when the model has more than one buffer or
/// uses an extension that may refer to buffer views itself (any but
/// KHR_texture_transform, KHR_mesh_quantization, KHR_materials_* and
/// KHR_texture_basisu).
bool dropUnreferencedData(tinygltf::Model& model);

}  // namespace octex::gltf_detail
