// Reading a glTF file into a tinygltf::Model by the rules loadGltfScene
// states (gltf_read.h): checked first (gltf_validate.h), buffers and images
// read only from the model's folder and only when they are regular files
// (gltf_file_access.h), embedded images kept encoded, nothing decoded.
// Private to formats/gltf.
#pragma once

#include <string>

#include <tiny_gltf.h>

#include "gltf_file_access.h"
#include "octex/status.h"

namespace octex::gltf_detail {

/// Loads `path` (.gltf, or .glb by its magic bytes) into `model`, recording
/// in `access` the model's folder and every file read. Errors are those
/// loadGltfScene lists for the file and its buffers, without the path.
Status loadTinyGltfModel(const std::string& path, bool allowOutsidePaths, ModelFileAccess& access,
                         tinygltf::Model& model);

}  // namespace octex::gltf_detail
