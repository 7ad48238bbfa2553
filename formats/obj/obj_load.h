// Reading a Wavefront OBJ into texture space (DESIGN.md §9): the adapter
// between tinyobjloader and octex's scene. Private to formats (loadScene,
// scene_read.h, is its entry).
#pragma once

#include <string>

#include "octex/gltf_read.h"

namespace octex::obj_detail {

/// See loadScene (scene_read.h) for what an OBJ becomes and its errors.
Result<GltfScene> loadObjScene(const std::string& path, const GltfLoadOptions& options);

}  // namespace octex::obj_detail
