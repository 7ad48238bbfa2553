// appendHistory: one more entry in a texture's "history".
#include "octex_cli/history.h"

#include <filesystem>

#include "octex/versions.h"

namespace octex::cli {

Status appendHistory(const Context& ctx, Report& metadata, Report settings) {
    if (!metadata.is_object()) return invalidData("metadata is not a JSON object");
    Report& history = metadata["history"];
    if (history.is_null()) history = Report::array();
    if (!history.is_array()) return invalidData("metadata \"history\" is not an array");
    history.push_back({{"tool", ctx.toolName()}, {"version", octexVersion()}, {"settings", std::move(settings)}});
    return Status::ok();
}

Report meshSettings(const std::string& modelPath, const GltfScene& scene) {
    Report settings = {{"asset", std::filesystem::path(modelPath).filename().string()},
                       {"mesh_fingerprint", scene.meshFingerprint}};
    if (scene.subdividedPrimitives > 0) settings["subdivision"] = subdivisionSettings(scene);
    return settings;
}

Report subdivisionSettings(const GltfScene& scene) {
    return {{"scheme", scene.subdivision.scheme ? toString(*scene.subdivision.scheme) : "by the meshes' extras"},
            {"level", scene.subdivision.level},
            {"limit", scene.subdivision.limit},
            {"primitives", scene.subdividedPrimitives}};
}

}  // namespace octex::cli
