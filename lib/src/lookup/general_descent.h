// GeneralDescent: the N×N×N descent keeping one neighbourhood per level, for any tree (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ancestor_boxes.h"
#include "neighbourhood.h"
#include "octex/status.h"
#include "sampler_state.h"

namespace octex::lookup {

// The descent of lookup.h for N = 3 (Smooth) or 5 (Quartic): leaves at any
// depths, held values, virtual cells. It keeps the neighbourhoods of its last
// descent, one per level, and restarts from the deepest level the next point
// shares. Where the texture's colour depth C is known (TextureInfo), the
// levels above C - 1 are boxes of nodes (ancestor_boxes.h), and the
// neighbourhoods begin at C - 1.
template <int N>
class GeneralDescent {
public:
    // Looks up the point of `state` into out.
    Status lookup(SamplerState& state, float* out);
    // Forgets the kept neighbourhoods.
    void forget() {
        m_top = -1;
        m_boxes.forget();
    }

private:
    AncestorBoxes m_boxes;  // levels 0..C-2, over the cells around the point at C - 1
    std::vector<Level<N>> m_levels;
    int m_top = -1;                // deepest level built by the last descent; -1: none
    std::array<int64_t, 3> m_q{};  // the cell of that descent's point at the texture's depth
};

extern template class GeneralDescent<3>;
extern template class GeneralDescent<5>;

}  // namespace octex::lookup
