// Texture sets named by a pattern with {role} (texture_set.h).
#include "octex_cli/texture_set.h"

#include <cstring>

namespace octex::cli {

bool isTextureSet(const std::string& pattern) { return pattern.find(kRolePlaceholder) != std::string::npos; }

std::string textureOfRole(const std::string& pattern, const std::string& role) {
    const size_t at = pattern.find(kRolePlaceholder);
    if (at == std::string::npos) return pattern;
    return pattern.substr(0, at) + role + pattern.substr(at + std::strlen(kRolePlaceholder));
}

}  // namespace octex::cli
