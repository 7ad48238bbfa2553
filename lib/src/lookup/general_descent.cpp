// GeneralDescent: the N×N×N descent with held values and virtual cells, one neighbourhood kept per level.
#include "general_descent.h"

#include <algorithm>

#include "step_tables.h"

namespace octex::lookup {

namespace {

// A node: its held value at its level, or empty there when it has none.
inline void setNode(Cell& c, const ValueDecoder& decoder, const NodeBlock* block, uint32_t node) {
    const uint8_t* held = block->heldValues ? block->held(node) : nullptr;
    if (held)
        setLeaf(c, decoder, held);
    else
        setEmpty(c);
    c.block = block;
    c.node = node;
}

// Level 0: the root in the centre, empty cells around it.
template <int N>
void startLevel(SamplerState& s, Level<N>& level) {
    constexpr int R = N / 2;
    level.centre = {0, 0, 0};
    for (Cell& c : level.cells) setEmpty(c);
    Cell& root = level.cells[R + N * (R + N * R)];
    setNode(root, s.decoder, &s.session->top(), 0);
    level.anyNode = true;
    level.anyColour = root.w != 0.0f;
    level.sparse = false;
}

// Level d (the colour depth - 1) from the ancestor boxes: the nodes holding
// the cells of level d + 1 around the point, the main parents of the next
// step; no cell has colour, so the level is sparse.
template <int N>
void boxLevel(SamplerState& s, const AncestorBox& box, Level<N>& level, int d) {
    constexpr int R = N / 2;
    for (int a = 0; a < 3; ++a) level.centre[size_t(a)] = s.q[size_t(a)] >> (s.depth - d);
    for (Cell& c : level.cells) setEmpty(c);
    bool anyNode = false;
    for (int z = 0; z < box.size[2]; ++z)
        for (int y = 0; y < box.size[1]; ++y)
            for (int x = 0; x < box.size[0]; ++x) {
                const PathNode& node = box.cells[x + 3 * y + 9 * z];
                if (!node.block) continue;
                const int64_t at[3] = {box.lo[0] + x, box.lo[1] + y, box.lo[2] + z};
                int index = 0;
                for (int a = 3; a-- > 0;) index = N * index + int(at[a] - (level.centre[size_t(a)] - R));
                level.cells[index].block = node.block;
                level.cells[index].node = node.node;
                anyNode = true;
            }
    level.anyNode = anyNode;
    level.anyColour = false;
    level.sparse = true;
}

// Whether a kid of level d + 1 is a leaf or a node with a held value,
// given that level d has no colour (so virtual kids have none).
template <int N>
bool kidsHaveColour(SamplerState& s, const typename StepTable<N>::Main* mains, const Level<N>& parents, int d,
                    bool& colour) {
    colour = true;
    for (int m = 0; m < StepTable<N>::kMains; ++m) {
        const Cell& parent = parents.cells[mains[m].parent];
        if (!parent.block) continue;
        const NodeHeader& h = parent.block->nodes[parent.node];
        if (h.leafMask & mains[m].kids) return true;
        // Held values: none to find above the block's colour depth.
        if (!s.info.hasHeldValues || d + 1 < parent.block->colourDepth) continue;
        const uint8_t interior = h.interiorMask() & mains[m].kids;
        for (int c = 0; c < 8; ++c) {
            if (!(interior >> c & 1u)) continue;
            PathNode child;
            if (!s.interiorChild(parent.block, parent.node, c, d, child)) return false;
            if (child.block->nodes[child.node].hasHeld()) return true;
        }
    }
    colour = false;
    return true;
}

// Level d + 1 without colour: only the main parents of the next step.
template <int N>
bool sparseStep(SamplerState& s, const StepTable<N>& table, int bits, const Level<N>& parents, Level<N>& kids, int d) {
    kids.sparse = true;
    kids.anyColour = false;
    kids.anyNode = false;
    if (d + 1 >= s.depth) return true;  // the last level: nothing below
    const typename StepTable<N>::Next* next = table.next[bits][s.childBits(d + 1)];
    bool anyNode = false;
    for (int m = 0; m < StepTable<N>::kMains; ++m) {
        Cell& kid = kids.cells[next[m].kid];  // only its node matters in a sparse level
        const Cell& parent = parents.cells[next[m].parent];
        const int c = next[m].child;
        kid.block = nullptr;
        if (!parent.block || !(parent.block->nodes[parent.node].interiorMask() >> c & 1u)) continue;
        PathNode child;
        if (!s.interiorChild(parent.block, parent.node, c, d, child)) return false;
        kid.block = child.block;
        kid.node = child.node;
        anyNode = true;
    }
    kids.anyNode = anyNode;
    return true;
}

// A virtual cell: the refinement of the parents around it.
template <int N>
void refine(const Level<N>& parents, const AxisChild& ax, const AxisChild& ay, const AxisChild& az, Cell& out) {
    Float4 v = {0.0f, 0.0f, 0.0f, 0.0f};
    float w = 0.0f;
    for (int tz = 0; tz < az.taps; ++tz) {
        for (int ty = 0; ty < ay.taps; ++ty) {
            const float wyz = ay.tap[ty].weight * az.tap[tz].weight;
            const Cell* row = &parents.cells[N * (ay.tap[ty].index + N * az.tap[tz].index)];
            for (int tx = 0; tx < ax.taps; ++tx) {
                const Cell& c = row[ax.tap[tx].index];
                if (c.w == 0.0f) continue;  // empty: contributes nothing (its colour is 0 too)
                const float k = wyz * ax.tap[tx].weight;
                v += k * c.v;
                w += k * c.w;
            }
        }
    }
    out.v = v;
    out.w = w;
    out.block = nullptr;
}

// Builds every cell of level d + 1: a node's kids are its children, other
// kids virtual cells.
template <int N>
bool fullStep(SamplerState& s, const StepTable<N>& table, int bits, const Level<N>& parents, Level<N>& kids, int d) {
    const typename StepTable<N>::Kid* source = table.kid[bits];
    const AxisChild* ax = table.axis.child[bits & 1];
    const AxisChild* ay = table.axis.child[bits >> 1 & 1];
    const AxisChild* az = table.axis.child[bits >> 2 & 1];
    bool anyNode = false, anyColour = false;
    for (int k = 0; k < StepTable<N>::kCells; ++k) {
        Cell& kid = kids.cells[k];
        const typename StepTable<N>::Kid& from = source[k];
        const Cell& parent = parents.cells[from.parent];
        if (!parent.block) {
            if (parents.anyColour)
                refine(parents, ax[from.x], ay[from.y], az[from.z], kid);
            else
                setEmpty(kid);
        } else {
            const NodeHeader& h = parent.block->nodes[parent.node];
            const int c = from.child;
            if (!(h.childMask >> c & 1u)) {
                setEmpty(kid);
            } else if (h.leafMask >> c & 1u) {
                setLeaf(kid, s.decoder, parent.block->leaf(parent.node, c));
            } else {
                PathNode child;
                if (!s.interiorChild(parent.block, parent.node, c, d, child)) return false;
                setNode(kid, s.decoder, child.block, child.node);
                anyNode = true;
            }
        }
        anyColour |= kid.w != 0.0f;
    }
    kids.anyNode = anyNode;
    kids.anyColour = anyColour;
    kids.sparse = false;
    return true;
}

// Builds level d + 1 from level d around the point; false with `failure`
// set when a block cannot be loaded.
template <int N>
bool step(SamplerState& s, const Level<N>& parents, Level<N>& kids, int d) {
    const StepTable<N>& table = stepTable<N>();
    const int bits = s.childBits(d);
    const int shift = s.depth - d - 1;
    for (int a = 0; a < 3; ++a) kids.centre[size_t(a)] = s.q[size_t(a)] >> shift;
    if (!parents.anyColour) {
        bool colour;
        if (!kidsHaveColour(s, table.main[bits], parents, d, colour)) return false;
        if (!colour) return sparseStep(s, table, bits, parents, kids, d);
    }
    return fullStep(s, table, bits, parents, kids, d);
}

}  // namespace

template <int N>
Status GeneralDescent<N>::lookup(SamplerState& s, float* out) {
    if (m_levels.empty()) m_levels.resize(size_t(s.depth) + 1);
    // The first level kept as a neighbourhood: C - 1, or the root's.
    const int first = s.info.colourDepth >= 2 ? s.info.colourDepth - 1 : 0;
    int d = -1;
    if (m_top >= 0) {
        const int shared = s.sharedDepth(m_q);
        d = std::min(shared, m_top);
        // A sparse level kept only the main parents toward the last point's
        // next cell; where the next cell differs, rebuild it.
        if (d == shared && shared < s.depth && m_levels[size_t(d)].sparse) --d;
        if (d >= first) s.stats.levelsReused += uint64_t(d - first) + 1;
    }
    if (d < first) {
        if (first == 0) {
            startLevel(s, m_levels[0]);
        } else {
            if (!m_boxes.descend<N>(s, first + 1, "colour depth")) return s.failure;
            boxLevel(s, m_boxes.box(first), m_levels[size_t(first)], first);
        }
        d = first;
        ++s.stats.levelsComputed;
    }
    m_top = -1;  // until the descent below completes
    m_q = s.q;
    for (; d < s.depth && m_levels[size_t(d)].anyNode; ++d) {
        if (!step(s, m_levels[size_t(d)], m_levels[size_t(d) + 1], d)) return s.failure;
        ++s.stats.levelsComputed;
    }
    m_top = d;

    const Level<N>& level = m_levels[size_t(d)];
    if (level.sparse) {  // no colour anywhere in the neighbourhood
        s.noColour(out);
        s.stencil.cells = nullptr;
        s.stencil.size = N;
        s.stencil.depth = d;
        s.stencil.centre = level.centre;
        s.stencilStale = true;
        return Status::ok();
    }
    s.finish(level, d, out);
    return Status::ok();
}

template class GeneralDescent<3>;
template class GeneralDescent<5>;

}  // namespace octex::lookup
