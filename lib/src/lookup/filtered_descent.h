// FilteredDescent: minification down the point's path of nodes (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neighbourhood.h"
#include "octex/status.h"
#include "sampler_state.h"

namespace octex::lookup {

// The value of one integer level of a filtered look-up (lookup.h,
// Minification). It keeps the nodes of its last descent and restarts from
// the deepest one the next point shares, as NearestDescent does.
class FilteredDescent {
public:
    // The value at `level` (0 <= level < the texture's depth) for the point of
    // `state`, into out; or *usePoint set when the point look-up stands for it.
    Status levelValue(SamplerState& state, int level, float* out, bool* usePoint);
    // Forgets the kept path.
    void forget() { m_top = -1; }

private:
    std::vector<PathNode> m_path;  // the nodes of the last descent, by depth
    int m_top = -1;                // the deepest depth of m_path that is known; -1: none
    std::array<int64_t, 3> m_q{};  // the cell of its point at the texture's depth
};

}  // namespace octex::lookup
