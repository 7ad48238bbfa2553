// The refinement of a cell into its children (virtualChild, the one statement
// of the rule outside the look-up) and refineLeaves.
#include <algorithm>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "octex/refinement.h"
#include "octex/tree_edit.h"

namespace octex {

void RefinementNeighbourhood::set(const ChannelLayout& layout, int at, const uint8_t* value) {
    decodeValue(layout, value, linear[size_t(at)].data());
    coverage[size_t(at)] = 1.0f;
}

float virtualChild(const RefinementNeighbourhood& around, int child, float* out) {
    constexpr const float* kWeight = RefinementWeights<3>::kWeight;  // [0] main, [1] toward
    const int side[3] = {(child & 1) ? 1 : -1, (child & 2) ? 1 : -1, (child & 4) ? 1 : -1};
    double sum[4] = {}, coverage = 0.0;
    // Corner t of the 2×2×2 cells the child reads: per axis, bit set means toward its side.
    for (int t = 0; t < 8; ++t) {
        const int at =
            RefinementNeighbourhood::slot((t & 1) ? side[0] : 0, (t & 2) ? side[1] : 0, (t & 4) ? side[2] : 0);
        if (around.coverage[size_t(at)] == 0.0f) continue;
        const double w =
            double(kWeight[(t & 1) ? 1 : 0]) * double(kWeight[(t & 2) ? 1 : 0]) * double(kWeight[(t & 4) ? 1 : 0]);
        for (int ch = 0; ch < around.channels; ++ch) sum[ch] += w * double(around.linear[size_t(at)][size_t(ch)]);
        coverage += w * double(around.coverage[size_t(at)]);
    }
    for (int ch = 0; ch < around.channels; ++ch)
        out[ch] = coverage > 0.0 ? float(sum[ch] / coverage) : std::numeric_limits<float>::quiet_NaN();
    return float(coverage);
}

namespace {

// The cells of one tree as a NeighbourhoodRule reads them, virtual cells
// remembered across calls.
class CellReader {
public:
    CellReader(const Octree& tree, const NeighbourhoodRule& rule) : m_tree(tree), m_rule(rule) {}

    RefinementNeighbourhood around(const CellCoord& cell) {
        RefinementNeighbourhood out;
        out.channels = m_tree.layout().channels;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (const auto at = offsetCell(cell, dx, dy, dz))
                        read(*at, out, RefinementNeighbourhood::slot(dx, dy, dz));
        return out;
    }

private:
    struct Premultiplied {
        std::array<float, 4> linear{};
        float coverage = 0.0f;
    };

    void read(const CellCoord& cell, RefinementNeighbourhood& out, int slot) {
        const Octree::Location loc = m_tree.locate(cell);
        const uint8_t* value = nullptr;
        if (loc.kind == Octree::Location::Kind::Node) {
            value = m_tree.heldValue(loc.node);
            if (!value && m_rule.nodeValues) value = m_rule.nodeValues + size_t(loc.node) * m_tree.bytesPerValue();
        } else if (loc.cell.depth < cell.depth && m_rule.virtualCells) {
            const Premultiplied v = virtualCell(cell);
            out.linear[size_t(slot)] = v.linear;
            out.coverage[size_t(slot)] = v.coverage;
            return;
        } else if (loc.kind == Octree::Location::Kind::Leaf) {
            value = m_tree.leafValue(loc.node, loc.child);
        }
        if (value) out.set(m_tree.layout(), slot, value);
    }

    // A cell inside a shallower leaf or empty cell: the refinement of its parent's neighbourhood.
    Premultiplied virtualCell(const CellCoord& cell) {
        const uint64_t key = cellKey(cell);
        if (const auto found = m_virtual.find(key); found != m_virtual.end()) return found->second;
        Premultiplied v;
        float colour[4];
        v.coverage = virtualChild(around(cell.parent()), cell.childIndex(), colour);
        if (v.coverage > 0.0f)
            for (int ch = 0; ch < m_tree.layout().channels; ++ch) v.linear[size_t(ch)] = colour[ch] * v.coverage;
        m_virtual.emplace(key, v);
        return v;
    }

    const Octree& m_tree;
    const NeighbourhoodRule m_rule;
    std::unordered_map<uint64_t, Premultiplied> m_virtual;  // cellKey -> virtual cell
};

}  // namespace

RefinementNeighbourhood refinementNeighbourhood(const Octree& tree, const CellCoord& cell,
                                                const NeighbourhoodRule& rule) {
    return CellReader(tree, rule).around(cell);
}

Result<Octree> refineLeaves(const Octree& tree, const std::vector<CellCoord>& leaves, const OctreeLimits& limits) {
    const size_t bytes = tree.bytesPerValue();
    std::unordered_set<uint64_t> refined;
    std::vector<LeafSample> children;
    NodeValues carried = collectNodeValues(tree);
    CellReader reader(tree, NeighbourhoodRule{});
    for (const CellCoord& cell : leaves) {
        const auto refuse = [&cell](const char* why) {
            return invalidArgument("cell (" + std::to_string(cell.depth) + ", " + std::to_string(cell.i) + ", " +
                                   std::to_string(cell.j) + ", " + std::to_string(cell.k) + ") " + why);
        };
        const uint64_t perAxis = cell.depth >= 0 && cell.depth <= kMaxDepth ? uint64_t(1) << cell.depth : 0;
        if (cell.i >= perAxis || cell.j >= perAxis || cell.k >= perAxis) return refuse("is not a cell");
        const Octree::Location loc = tree.locate(cell);
        if (loc.kind != Octree::Location::Kind::Leaf || loc.cell != cell) return refuse("is not a leaf");
        if (cell.depth >= tree.maxDepth()) return refuse("is at the maximum depth and cannot be refined");
        if (!refined.insert(cellKey(cell)).second) continue;

        const uint8_t* old = tree.leafValue(loc.node, loc.child);
        StoredValue held{};
        std::copy(old, old + bytes, held.begin());
        carried.held[cellKey(cell)] = held;
        const RefinementNeighbourhood around = reader.around(cell);
        for (int c = 0; c < 8; ++c) {
            LeafSample s;
            s.cell = cell.child(c);
            float linear[4];
            virtualChild(around, c, linear);
            encodeValue(tree.layout(), linear, s.value.data());
            s.normalFlags = tree.normalFlags(loc.node);
            children.push_back(s);
        }
    }
    std::vector<LeafSample> out = collectLeaves(tree);
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](const LeafSample& s) { return refined.count(cellKey(s.cell)) != 0; }),
              out.end());
    out.insert(out.end(), children.begin(), children.end());
    return rebuildOctree(tree.layout(), tree.root(), tree.maxDepth(), std::move(out), carried, limits);
}

}  // namespace octex
