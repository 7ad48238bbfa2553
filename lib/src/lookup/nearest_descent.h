// NearestDescent: the path of nodes from the root to the leaf holding the point (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neighbourhood.h"
#include "octex/status.h"
#include "sampler_state.h"

namespace octex::lookup {

// The Nearest filter's descent. It keeps the nodes of its last descent and
// restarts from the deepest one the next point shares.
class NearestDescent {
public:
    // Looks up the point of `state` into out: the leaf holding it, NaN in an empty cell.
    Status lookup(SamplerState& state, float* out);
    // Forgets the kept path.
    void forget() { m_top = -1; }

private:
    std::vector<PathNode> m_path;  // the nodes of the last descent, by depth
    int m_top = -1;                // the depth it stopped at; -1: none
    std::array<int64_t, 3> m_q{};  // the cell of its point at the texture's depth
};

}  // namespace octex::lookup
