// loadScene: OBJ or glTF by the file's name (scene_read.h).
#include "octex/scene_read.h"

#include <cctype>

#include "../obj/obj_load.h"

namespace octex {

Result<GltfScene> loadScene(const std::string& path, const GltfLoadOptions& options) {
    std::string tail = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
    for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (tail != ".obj") return loadGltfScene(path, options);
    Result<GltfScene> scene = obj_detail::loadObjScene(path, options);
    if (!scene.isOk()) return scene.status().withContext(path);
    return scene;
}

}  // namespace octex
