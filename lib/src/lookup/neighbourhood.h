// What a descent carries: a node of a block, a neighbourhood cell, a level of N×N×N cells (look-up internal).
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "octex/node_block.h"
#include "value_decoder.h"

namespace octex::lookup {

// What a look-up writes in every channel where there is no colour.
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A node and the block holding it.
struct PathNode {
    const NodeBlock* block;
    uint32_t node;
};

// One cell of a neighbourhood: premultiplied linear channels and coverage, and
// the node it is when it is one (block != nullptr).
struct Cell {
    Float4 v;
    float w;
    uint32_t node;
    const NodeBlock* block;
};

// The N×N×N cells around the point at one level, x fastest.
template <int N>
struct Level {
    std::array<int64_t, 3> centre;
    bool anyNode;    // some cell the descent goes on from is a node
    bool anyColour;  // some cell has coverage: virtual cells below may too
    // No cell has colour, and only the next step's main parents were built
    // (the other cells are empty or nodes without held values, and stale).
    bool sparse;
    Cell cells[N * N * N];
};

// A leaf (or a held value): its decoded channels, full coverage, no node.
inline void setLeaf(Cell& c, const ValueDecoder& decoder, const uint8_t* value) {
    c.v = decoder.decode4(value);  // the channels a layout lacks stay 0
    c.w = 1.0f;
    c.block = nullptr;
}

// An empty cell: no colour, no coverage, no node.
inline void setEmpty(Cell& c) {
    c.v = Float4{0.0f, 0.0f, 0.0f, 0.0f};
    c.w = 0.0f;
    c.block = nullptr;
}

}  // namespace octex::lookup
