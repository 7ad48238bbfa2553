// UniformDescent: the boxes of ancestor nodes down to the leaf depth, then the N×N×N leaf cells.
#include "uniform_descent.h"

#include <algorithm>
#include <string>

namespace octex::lookup {

namespace {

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
    const int leafDepth = s.info.leafDepth;
    const int top = leafDepth - 1;  // the level of the nodes holding the cells
    if (!m_boxes.descend<N>(s, leafDepth, "leaf depth")) return s.failure;
    const std::array<int64_t, 3>& centre = m_boxes.centre();
    if (!m_haveLeafLevel || centre != m_leaves[m_current].centre) {
        // Cells the last point's neighbourhood also holds are copied from it.
        const Level<N>* last = m_haveLeafLevel ? &m_leaves[m_current] : nullptr;
        if (!leafLevel<N>(s, m_boxes.box(top), centre, last, m_leaves[1 - m_current], top)) return s.failure;
        m_current = 1 - m_current;
        m_haveLeafLevel = true;
    }
    s.finish(m_leaves[m_current], leafDepth, out);
    return Status::ok();
}

template class UniformDescent<3>;
template class UniformDescent<5>;

}  // namespace octex::lookup
