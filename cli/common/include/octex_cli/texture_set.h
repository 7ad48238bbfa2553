// A texture set named by a pattern (DESIGN.md §12): one file per map role,
// "{role}" in the pattern replaced by the role's name (baseColor, emissive,
// metallicRoughness, occlusion, normal), as `uv2oct --map all -o
// 'OUT.{role}.oct'` writes them and oct-render --texture-set and
// oct-info --compare-2d read them.
#pragma once

#include <string>

namespace octex::cli {

/// The placeholder a set's pattern holds.
inline constexpr const char* kRolePlaceholder = "{role}";

/// Whether `pattern` names a set (holds kRolePlaceholder).
bool isTextureSet(const std::string& pattern);

/// The file of `role` in the set: `pattern` with its first kRolePlaceholder
/// replaced by `role` (unchanged when it has none).
std::string textureOfRole(const std::string& pattern, const std::string& role);

}  // namespace octex::cli
