// The flags of every tool that reads a model (DESIGN.md §9, §11): where its
// files may lie, and its subdivision.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/status.h"

namespace octex::cli {

/// --allow-outside-paths, --subdiv catmull-clark|loop, --subdiv-level N
/// (1..8, default 2) and --limit.
struct ModelFlags {
    bool allowOutsidePaths = false;
    std::string subdiv;
    int subdivLevel = 2;
    bool limit = false;

    /// Declares the flags on `app`, each needing `needs` when given (the
    /// option that names the model).
    void add(CLI::App& app, CLI::Option* needs = nullptr);
    /// The load options they ask for (--subdiv-level and --limit without
    /// --subdiv apply to the glTF meshes whose extras ask for subdivision).
    GltfLoadOptions loadOptions() const;
};

}  // namespace octex::cli
