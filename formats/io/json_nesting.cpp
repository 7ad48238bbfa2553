// jsonNestsDeeperThan: one pass over the bytes, tracking strings and escapes.
#include "json_nesting.h"

namespace octex {

bool jsonNestsDeeperThan(std::string_view text, int maxDepth) {
    int depth = 0;
    bool inString = false, escaped = false;
    for (const char c : text) {
        if (inString) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) return true;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return false;
}

}  // namespace octex
