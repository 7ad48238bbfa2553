// The octree texture: location, statistics and comparison.
#include "octex/octree.h"

#include <cmath>
#include <cstring>

namespace octex {

uint8_t normalFlagFor(const std::array<double, 3>& n) {
    int axis = -1;
    double best = 0.0;
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(n[a])) return 0;
        if (std::abs(n[a]) > best) {
            best = std::abs(n[a]);
            axis = a;
        }
    }
    if (axis < 0) return 0;
    return uint8_t(1u << (2 * axis + (n[axis] < 0.0 ? 1 : 0)));
}

Octree::Octree(const ChannelLayout& layout, const RootCube& root, int maxDepth)
    : m_layout(layout),
      m_root(root),
      m_maxDepth(maxDepth),
      m_bytesPerValue(layout.bytesPerValue()),
      m_nodes(1),
      m_firstChild(1, 1),
      m_firstLeaf(1, 0) {}

void Octree::setNodeValue(std::vector<uint8_t>& slots, uint8_t bit, NodeIndex n, const uint8_t* value) {
    if (slots.empty()) slots.resize(m_nodes.size() * m_bytesPerValue);
    std::memcpy(&slots[size_t(n) * m_bytesPerValue], value, m_bytesPerValue);
    m_nodes[n].flags |= bit;
}

void Octree::setHeldValue(NodeIndex n, const uint8_t* value) { setNodeValue(m_heldValues, kHeldBit, n, value); }
void Octree::setMipValue(NodeIndex n, const uint8_t* value) { setNodeValue(m_mipValues, kMipBit, n, value); }

void Octree::setNormalFlags(NodeIndex n, uint8_t flags) {
    m_nodes[n].flags = uint8_t((m_nodes[n].flags & ~kNormalAll) | (flags & kNormalAll));
}

NodeBlock Octree::nodeBlock() const {
    NodeBlock b;
    b.nodes = m_nodes.data();
    b.firstChild = m_firstChild.data();
    b.firstLeaf = m_firstLeaf.data();
    b.leafValues = m_leafValues.data();
    b.heldValues = m_heldValues.empty() ? nullptr : m_heldValues.data();
    b.mipValues = m_mipValues.empty() ? nullptr : m_mipValues.data();
    b.nodeCount = m_nodes.size();
    b.bytesPerValue = m_bytesPerValue;
    return b;
}

Octree::Location Octree::locate(const CellCoord& target) const {
    NodeIndex n = kRoot;
    for (int d = 0; d < target.depth; ++d) {
        const CellCoord cell = target.ancestor(d + 1);
        const int c = cell.childIndex();
        if (!(childMask(n) >> c & 1u)) return {Location::Kind::Empty, cell, n, c};
        if (leafMask(n) >> c & 1u) return {Location::Kind::Leaf, cell, n, c};
        n = childNode(n, c);
    }
    return {Location::Kind::Node, target, n, -1};
}

std::optional<Octree::Location> Octree::locate(const std::array<double, 3>& p, int depth) const {
    const std::optional<CellCoord> cell = m_root.cellAt(p, depth);
    if (!cell) return std::nullopt;
    return locate(*cell);
}

OctreeStats Octree::stats() const {
    struct Counter {
        OctreeStats& s;
        void node(NodeIndex, const CellCoord& c) { ++s.nodesPerDepth[size_t(c.depth)]; }
        void leaf(NodeIndex, int, const CellCoord& c, const uint8_t*) {
            ++s.leavesPerDepth[size_t(c.depth)];
            if (c.depth > s.deepestLeaf) s.deepestLeaf = c.depth;
        }
    };
    OctreeStats s;
    visitDepthFirst(Counter{s});
    s.nodes = nodeCount();
    s.leaves = leafCount();
    for (NodeIndex n = 0; n < nodeCount(); ++n) {
        s.heldValues += hasHeldValue(n);
        s.mipValues += hasMipValue(n);
    }
    s.memoryBytes = memoryBytes();
    return s;
}

size_t Octree::memoryBytes() const {
    return m_nodes.size() * sizeof(NodeHeader) + m_firstChild.size() * sizeof(uint32_t) +
           m_firstLeaf.size() * sizeof(uint32_t) + m_leafValues.size() + m_heldValues.size() + m_mipValues.size();
}

bool Octree::operator==(const Octree& o) const {
    return m_layout == o.m_layout && m_root == o.m_root && m_maxDepth == o.m_maxDepth && m_nodes == o.m_nodes &&
           m_firstChild == o.m_firstChild && m_firstLeaf == o.m_firstLeaf && m_leafValues == o.m_leafValues &&
           m_heldValues == o.m_heldValues && m_mipValues == o.m_mipValues;
}

}  // namespace octex
