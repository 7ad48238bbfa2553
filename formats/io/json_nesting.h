// How deep a JSON text nests, found without parsing it (internal to formats):
// nlohmann's parser and tinygltf recurse once per level, so a text nesting
// too deep would overflow the stack before any parser could refuse it.
#pragma once

#include <string_view>

namespace octex {

/// Whether arrays and objects in `text` nest deeper than `maxDepth` levels.
/// Brackets inside strings (escapes included) do not count; malformed text is
/// left for the parser to refuse.
bool jsonNestsDeeperThan(std::string_view text, int maxDepth);

}  // namespace octex
