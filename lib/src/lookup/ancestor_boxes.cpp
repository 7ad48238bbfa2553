// AncestorBoxes: one box of nodes per level above the cells around the point, kept for the next point.
#include "ancestor_boxes.h"

#include <algorithm>
#include <string>

namespace octex::lookup {

namespace {

// Cell `cell` of the box below `parents`: child c of the parent in `slot`.
__attribute__((always_inline)) inline bool boxChild(SamplerState& s, const AncestorBox& parents, int slot, int c, int d,
                                                    int depth, const char* promise, PathNode& cell) {
    const PathNode& parent = parents.cells[slot];
    cell.block = nullptr;
    if (!parent.block) return true;
    const NodeHeader& h = parent.block->nodes[parent.node];
    if (!(h.childMask >> c & 1u)) return true;
    if (h.leafMask >> c & 1u) {
        s.failure = invalidData("a leaf at depth " + std::to_string(d + 1) + " above the texture's " + promise + " " +
                                std::to_string(depth));
        return false;
    }
    return s.interiorChild(parent.block, parent.node, c, d, cell);
}

// The box one level down: each cell the child of its parent in `parents`.
// Per axis, cell x is child (b + x) & 1 of parent (b + x) >> 1 of the
// parents' box, b being the parity of the box's first cell.
bool boxStep(SamplerState& s, const AncestorBox& parents, AncestorBox& box, int d, int depth, const char* promise) {
    const int bx = int(box.lo[0] & 1), by = int(box.lo[1] & 1), bz = int(box.lo[2] & 1);
    if ((box.size[0] | box.size[1] | box.size[2]) == 1)  // one cell: one path (most levels)
        return boxChild(s, parents, 0, bx | by << 1 | bz << 2, d, depth, promise, box.cells[0]);
    for (int z = 0; z < box.size[2]; ++z) {
        for (int y = 0; y < box.size[1]; ++y) {
            const int row = 3 * ((by + y) >> 1) + 9 * ((bz + z) >> 1);
            const int rowBits = ((by + y) & 1) << 1 | ((bz + z) & 1) << 2;
            for (int x = 0; x < box.size[0]; ++x) {
                if (!boxChild(s, parents, row + ((bx + x) >> 1), ((bx + x) & 1) | rowBits, d, depth, promise,
                              box.cells[x + 3 * y + 9 * z]))
                    return false;
            }
        }
    }
    return true;
}

}  // namespace

template <int N>
bool AncestorBoxes::descend(SamplerState& s, int depth, const char* promise) {
    constexpr int R = N / 2;
    const int top = depth - 1;  // the level of the nodes holding the cells
    if (depth != m_depth) {
        m_boxes.resize(size_t(depth));
        m_depth = depth;
        m_top = -1;
    }
    std::array<int64_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
        m_centre[size_t(a)] = s.q[size_t(a)] >> (s.depth - depth);
        lo[size_t(a)] = (m_centre[size_t(a)] - R) >> 1;  // arithmetic: -1 stays outside
        hi[size_t(a)] = (m_centre[size_t(a)] + R) >> 1;
    }
    int d;
    if (m_top < 0) {
        d = -1;
    } else {
        const uint64_t diff = uint64_t(lo[0] ^ m_lo[0]) | uint64_t(lo[1] ^ m_lo[1]) | uint64_t(lo[2] ^ m_lo[2]) |
                              uint64_t(hi[0] ^ m_hi[0]) | uint64_t(hi[1] ^ m_hi[1]) | uint64_t(hi[2] ^ m_hi[2]);
        const int bits = diff ? 64 - __builtin_clzll(diff) : 0;
        d = std::max(std::min(top - bits, m_top), -1);  // boxes 0..d are the same
    }
    s.stats.levelsReused += uint64_t(d + 1);
    m_top = -1;
    m_lo = lo;
    m_hi = hi;
    for (; d < top; ++d) {
        AncestorBox& box = m_boxes[size_t(d + 1)];
        const int shift = top - (d + 1);
        for (int a = 0; a < 3; ++a) {
            box.lo[size_t(a)] = lo[size_t(a)] >> shift;
            box.size[size_t(a)] = int((hi[size_t(a)] >> shift) - box.lo[size_t(a)]) + 1;
        }
        if (d < 0) {
            for (PathNode& c : box.cells) c.block = nullptr;
            const int64_t* l = box.lo.data();
            if (l[0] <= 0 && l[1] <= 0 && l[2] <= 0 && l[0] + box.size[0] > 0 && l[1] + box.size[1] > 0 &&
                l[2] + box.size[2] > 0)
                box.cells[-l[0] + 3 * (-l[1] + 3 * -l[2])] = {&s.session->top(), 0};
        } else if (!boxStep(s, m_boxes[size_t(d)], box, d, depth, promise)) {
            return false;
        }
        ++s.stats.levelsComputed;
    }
    m_top = top;
    return true;
}

template bool AncestorBoxes::descend<3>(SamplerState&, int, const char*);
template bool AncestorBoxes::descend<5>(SamplerState&, int, const char*);

}  // namespace octex::lookup
