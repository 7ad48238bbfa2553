// A loaded scene written out as a plain glTF model, for oct2atlas's output
// when the scene is not its file's own primitives (an OBJ, or subdivided
// meshes). Private to formats/gltf.
#pragma once

#include <tiny_gltf.h>

#include "octex/gltf_read.h"
#include "octex/status.h"

namespace octex::gltf_detail {

/// A glTF model of `scene`: a node and a mesh of one primitive per scene
/// primitive (its geometry: posedPositions, the refined surface of a
/// subdivided primitive, else its rest positions as loaded; TEXCOORD_n of its
/// UV sets; uint32 indices), the materials with their factors and maps
/// (image files by their resolved paths, embedded images in the one buffer;
/// KHR_texture_transform left out). `renumbered` gets the scene with each
/// primitive's node, meshIndex and primitiveIndex set to its place in it.
tinygltf::Model sceneModel(const GltfScene& scene, GltfScene& renumbered);

}  // namespace octex::gltf_detail
