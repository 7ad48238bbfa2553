// ModelFlags (model_flags.h).
#include "octex_cli/model_flags.h"

#include <vector>

#include "octex/subdivision.h"

namespace octex::cli {

void ModelFlags::add(CLI::App& app, CLI::Option* needs) {
    std::vector<CLI::Option*> added;
    added.push_back(app.add_flag("--allow-outside-paths", allowOutsidePaths,
                                 "read files the model names outside its folder (buffers, maps, material files: "
                                 "absolute or ../ paths; refused by default)"));
    added.push_back(
        app.add_option(
               "--subdiv", subdiv,
               "subdivide every mesh of the model, its faces as a control cage, by this scheme (OpenSubdiv); "
               "without it only glTF meshes whose extras ask for it are (DESIGN.md section 9). The texture lies "
               "on the control hull, so every level gets the same colours")
            ->check(CLI::IsMember({"catmull-clark", "loop"})));
    added.push_back(app.add_option("--subdiv-level", subdivLevel, "uniform subdivision levels (default 2)")
                        ->check(CLI::Range(1, kMaxSubdivisionLevel)));
    added.push_back(app.add_flag("--limit", limit, "place the subdivided vertices (and UVs) on the limit surface"));
    if (needs != nullptr)
        for (CLI::Option* o : added) o->needs(needs);
}

GltfLoadOptions ModelFlags::loadOptions() const {
    GltfLoadOptions options;
    options.allowOutsidePaths = allowOutsidePaths;
    if (!subdiv.empty()) options.subdivision.scheme = parseSubdivisionScheme(subdiv);
    options.subdivision.level = subdivLevel;
    options.subdivision.limit = limit;
    return options;
}

}  // namespace octex::cli
