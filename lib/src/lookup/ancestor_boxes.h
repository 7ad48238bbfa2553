// AncestorBoxes: the nodes above the N×N×N cells around a point at one depth, level by level (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neighbourhood.h"
#include "sampler_state.h"

namespace octex::lookup {

// The cells of one level that hold the cells wanted below: x fastest, stride 3.
struct AncestorBox {
    std::array<int64_t, 3> lo;  // the box's first cell per axis at its level
    std::array<int, 3> size;    // cells per axis, 1..3
    PathNode cells[27];         // the node, or no block where empty
};

// Where no level above a depth D has colour (no leaf or held value lies
// shallower than D: a texture's leaf depth, or its colour depth), a look-up
// needs above D only the nodes holding the N×N×N cells around the point at D
// and the nodes above those: at most N/2 + 1 cells per axis per level and,
// far above D, one, instead of a neighbourhood per level. Box k (level k,
// 0..D-1) holds the cells at level k over those of D. The boxes of the last
// point are kept; the next look-up rebuilds the levels below the deepest one
// it shares.
class AncestorBoxes {
public:
    // The boxes 0..depth-1 for the N×N×N cells around the point's cell at
    // `depth` (1..the texture's depth). False with state.failure set when a
    // block cannot be loaded or the tree breaks the promise with a leaf above
    // `depth` (`promise` names it in the message: "leaf depth"). Held values
    // above it are refused where the promise is made: exact for a tree in
    // memory, checked on every .octr tile as it loads (rules T18, T19).
    template <int N>
    bool descend(SamplerState& state, int depth, const char* promise);
    // Box `level` (0..depth-1) of the last descend().
    const AncestorBox& box(int level) const { return m_boxes[size_t(level)]; }
    // The point's cell at the depth of the last descend().
    const std::array<int64_t, 3>& centre() const { return m_centre; }
    // Forgets the kept boxes.
    void forget() { m_top = -1; }

private:
    std::vector<AncestorBox> m_boxes;
    int m_depth = -1;                       // the depth of the kept boxes
    int m_top = -1;                         // deepest box kept; -1: none
    std::array<int64_t, 3> m_lo{}, m_hi{};  // the last point's box at depth - 1
    std::array<int64_t, 3> m_centre{};
};

extern template bool AncestorBoxes::descend<3>(SamplerState&, int, const char*);
extern template bool AncestorBoxes::descend<5>(SamplerState&, int, const char*);

}  // namespace octex::lookup
