// UniformDescent: the N×N×N look-up when all leaves are at one depth and no node holds a value (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neighbourhood.h"
#include "octex/status.h"
#include "sampler_state.h"

namespace octex::lookup {

// The descent of a texture whose leaves are all at one depth D and whose nodes
// hold no values: no level above D has colour, so the look-up needs only the
// nodes at depth D - 1 that hold the N×N×N cells around the point, and the
// nodes above them: at most 3 per axis per level (the ancestors of those
// nodes), not a neighbourhood per level. Same cells, same B-spline, same bits
// as the general descent.
struct AncestorBox {
    std::array<int64_t, 3> lo;  // the box's first cell per axis at its level
    std::array<int, 3> size;    // cells per axis, 1..3
    PathNode cells[27];         // x fastest, stride 3: the node, or no block where empty
};

template <int N>
class UniformDescent {
public:
    // Looks up the point of `state` into out (state.info.leafDepth: D).
    Status lookup(SamplerState& state, float* out);
    // Forgets the kept boxes and leaf cells.
    void forget() {
        m_top = -1;
        m_haveLeafLevel = false;
    }

private:
    std::vector<AncestorBox> m_boxes;       // levels 0..D-1
    int m_top = -1;                         // deepest box built for the last point; -1: none
    std::array<int64_t, 3> m_lo{}, m_hi{};  // that point's nodes at depth D - 1, per axis
    bool m_haveLeafLevel = false;
    int m_current = 0;     // which of `m_leaves` is the last point's
    Level<N> m_leaves[2];  // the N×N×N cells at depth D (.centre: the point's cell there)
};

extern template class UniformDescent<3>;
extern template class UniformDescent<5>;

}  // namespace octex::lookup
