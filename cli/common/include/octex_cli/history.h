// The "history" of a texture's metadata (formats/oct/SPEC.md §4.4): one entry
// per tool that made or changed the texture, oldest first.
#pragma once

#include <string>

#include "octex/gltf_read.h"
#include "octex/status.h"
#include "octex_cli/context.h"
#include "octex_cli/json_report.h"

namespace octex::cli {

/// Appends {"tool": ctx.toolName(), "version": the octex release, "settings":
/// `settings`} to the "history" array of `metadata` (a JSON object: a new
/// texture's, or one read from a file, Report::parse), creating the array
/// when there is none. InvalidData when metadata is not an object or its
/// "history" is not an array.
Status appendHistory(const Context& ctx, Report& metadata, Report settings);

/// A history entry's record of the model a tool edited with:
/// {"asset": its file name, "mesh_fingerprint": GltfScene::meshFingerprint},
/// and "subdivision" (subdivisionSettings) when the model was subdivided.
Report meshSettings(const std::string& modelPath, const GltfScene& scene);

/// How a loaded scene was subdivided: {"scheme": "catmull-clark", "loop" or
/// "by the meshes' extras", "level", "limit", "primitives": how many}.
Report subdivisionSettings(const GltfScene& scene);

}  // namespace octex::cli
