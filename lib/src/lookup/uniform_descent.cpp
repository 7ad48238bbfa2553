// UniformDescent: the boxes of ancestor nodes down to the leaf depth, then the N×N×N leaf cells.
#include "uniform_descent.h"

#include <algorithm>
#include <string>

namespace octex::lookup {

namespace {

// Cell `cell` of the box below `parents`: child c of the parent in `slot`.
__attribute__((always_inline)) inline bool boxChild(SamplerState& s, const AncestorBox& parents, int slot, int c, int d,
                                                    PathNode& cell) {
    const PathNode& parent = parents.cells[slot];
    cell.block = nullptr;
    if (!parent.block) return true;
    const NodeHeader& h = parent.block->nodes[parent.node];
    if (!(h.childMask >> c & 1u)) return true;
    if (h.leafMask >> c & 1u) {
        s.failure = invalidData("a leaf at depth " + std::to_string(d + 1) + " above the texture's leaf depth " +
                                std::to_string(s.info.leafDepth));
        return false;
    }
    return s.interiorChild(parent.block, parent.node, c, d, cell);
}

// The box one level down: each cell the child of its parent in `parents`.
// Per axis, cell x is child (b + x) & 1 of parent (b + x) >> 1 of the
// parents' box, b being the parity of the box's first cell.
bool boxStep(SamplerState& s, const AncestorBox& parents, AncestorBox& box, int d) {
    const int bx = int(box.lo[0] & 1), by = int(box.lo[1] & 1), bz = int(box.lo[2] & 1);
    if ((box.size[0] | box.size[1] | box.size[2]) == 1)  // one cell: one path (most levels)
        return boxChild(s, parents, 0, bx | by << 1 | bz << 2, d, box.cells[0]);
    for (int z = 0; z < box.size[2]; ++z) {
        for (int y = 0; y < box.size[1]; ++y) {
            const int row = 3 * ((by + y) >> 1) + 9 * ((bz + z) >> 1);
            const int rowBits = ((by + y) & 1) << 1 | ((bz + z) & 1) << 2;
            for (int x = 0; x < box.size[0]; ++x) {
                if (!boxChild(s, parents, row + ((bx + x) >> 1), ((bx + x) & 1) | rowBits, d,
                              box.cells[x + 3 * y + 9 * z]))
                    return false;
            }
        }
    }
    return true;
}

// The N×N×N cells at the leaf depth around `centre`, from the nodes above them.
template <int N>
bool leafLevel(SamplerState& s, const AncestorBox& parents, const std::array<int64_t, 3>& centre, const Level<N>* last,
               Level<N>& level, int d) {
    constexpr int R = N / 2;
    level.centre = centre;
    level.sparse = false;
    level.anyNode = false;
    // The parents' masks and first leaves, read once each.
    struct Parent {
        uint8_t childMask, leafMask;
        const uint8_t* leaves;  // its first leaf value
    } parent[27];
    for (int z = 0; z < parents.size[2]; ++z)
        for (int y = 0; y < parents.size[1]; ++y)
            for (int x = 0; x < parents.size[0]; ++x) {
                const int slot = x + 3 * y + 9 * z;
                const PathNode& p = parents.cells[slot];
                if (!p.block) {
                    parent[slot] = {0, 0, nullptr};
                    continue;
                }
                const NodeHeader& h = p.block->nodes[p.node];
                if (h.interiorMask()) {
                    s.failure = invalidData("a node at depth " + std::to_string(d + 1) + ", the texture's leaf depth");
                    return false;
                }
                parent[slot] = {h.childMask, h.leafMask,
                                p.block->leafValues + size_t(p.block->firstLeaf[p.node]) * p.block->bytesPerValue};
            }
    const size_t bytesPerValue = s.info.layout.bytesPerValue();
    // Per axis, kid x is child (b + x) & 1 of parent (b + x) >> 1 in the box,
    // b being the parity of the first kid.
    // `from`: where kid x sits in the last point's neighbourhood, or -1.
    int slot[3][N], bit[3][N], from[3][N];
    for (int a = 0; a < 3; ++a) {
        const int b = int((centre[size_t(a)] - R) & 1);
        const int64_t shift = last ? centre[size_t(a)] - last->centre[size_t(a)] : int64_t(N);
        for (int x = 0; x < N; ++x) {
            slot[a][x] = (b + x) >> 1;
            bit[a][x] = (b + x) & 1;
            from[a][x] = x + shift >= 0 && x + shift < N ? int(x + shift) : -1;
        }
    }
    Cell* kid = level.cells;
    for (int z = 0; z < N; ++z) {
        for (int y = 0; y < N; ++y) {
            const int row = 3 * slot[1][y] + 9 * slot[2][z];
            const int rowBits = bit[1][y] << 1 | bit[2][z] << 2;
            const int lastRow = from[1][y] < 0 || from[2][z] < 0 ? -1 : N * (from[1][y] + N * from[2][z]);
            for (int x = 0; x < N; ++x, ++kid) {
                if (lastRow >= 0 && from[0][x] >= 0) {
                    *kid = last->cells[lastRow + from[0][x]];
                    continue;
                }
                const Parent& p = parent[row + slot[0][x]];
                const int c = bit[0][x] | rowBits;
                if (!(p.leafMask >> c & 1u)) {
                    setEmpty(*kid);
                    continue;
                }
                setLeaf(*kid, s.decoder, p.leaves + rankBelow(p.leafMask, c) * bytesPerValue);
            }
        }
    }
    return true;
}

}  // namespace

template <int N>
Status UniformDescent<N>::lookup(SamplerState& s, float* out) {
    constexpr int R = N / 2;
    const int leafDepth = s.info.leafDepth;
    const int top = leafDepth - 1;  // the level of the nodes holding the cells
    if (m_boxes.empty()) m_boxes.resize(size_t(leafDepth));
    std::array<int64_t, 3> centre, lo, hi;
    for (int a = 0; a < 3; ++a) {
        centre[size_t(a)] = s.q[size_t(a)] >> (s.depth - leafDepth);
        lo[size_t(a)] = (centre[size_t(a)] - R) >> 1;  // arithmetic: -1 stays outside
        hi[size_t(a)] = (centre[size_t(a)] + R) >> 1;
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
        } else if (!boxStep(s, m_boxes[size_t(d)], box, d)) {
            return s.failure;
        }
        ++s.stats.levelsComputed;
    }
    m_top = top;

    if (!m_haveLeafLevel || centre != m_leaves[m_current].centre) {
        // Cells the last point's neighbourhood also holds are copied from it.
        const Level<N>* last = m_haveLeafLevel ? &m_leaves[m_current] : nullptr;
        if (!leafLevel<N>(s, m_boxes[size_t(top)], centre, last, m_leaves[1 - m_current], top)) return s.failure;
        m_current = 1 - m_current;
        m_haveLeafLevel = true;
    }
    s.finish(m_leaves[m_current], leafDepth, out);
    return Status::ok();
}

template class UniformDescent<3>;
template class UniformDescent<5>;

}  // namespace octex::lookup
