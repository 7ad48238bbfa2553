// UniformDescent: the N×N×N look-up when all leaves are at one depth and no node holds a value (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ancestor_boxes.h"
#include "neighbourhood.h"
#include "octex/status.h"
#include "sampler_state.h"

namespace octex::lookup {

// The descent of a texture whose leaves are all at one depth D and whose nodes
// hold no values: no level above D has colour, so the look-up needs only the
// boxes of nodes above the N×N×N cells around the point at D
// (ancestor_boxes.h), then those cells. Same cells, same B-spline, same bits
// as the general descent.
template <int N>
class UniformDescent {
public:
    // Looks up the point of `state` into out (state.info.leafDepth: D).
    Status lookup(SamplerState& state, float* out);
    // Forgets the kept boxes and leaf cells.
    void forget() {
        m_boxes.forget();
        m_haveLeafLevel = false;
    }

private:
    AncestorBoxes m_boxes;  // levels 0..D-1
    bool m_haveLeafLevel = false;
    int m_current = 0;     // which of `m_leaves` is the last point's
    Level<N> m_leaves[2];  // the N×N×N cells at depth D (.centre: the point's cell there)
};

extern template class UniformDescent<3>;
extern template class UniformDescent<5>;

}  // namespace octex::lookup
