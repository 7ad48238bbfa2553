// The sparse octree texture in memory (paper §3.2 and Fig. 1, DESIGN.md §2).
//
// Representation. Node 0 is the root cell. Each node stores a mask of the
// children present, a mask of which present children are leaves, six normal
// flags and two indices: to the first of its interior children in the node
// array and to the first of its leaf values in the leaf-value array. A node's
// interior children are consecutive nodes and its leaves consecutive values,
// both in child-index order, so a child is found with a popcount of the mask
// below it. There are no per-leaf pointers: a leaf is only its value. Nodes are
// stored as three parallel arrays (3 bytes of masks and flags, 4 + 4 bytes of
// indices): 11 bytes per node, and `bytesPerValue()` per leaf.
//
// Node values. A node may carry a *held* value (its colour at its own level,
// read by point look-ups where it borders leaves) and a *mip* value (its
// filtered average, read only by minification). Each kind lives in its own
// array with one slot per node, allocated only once a node has one; a flag per
// node says which slots are set (DESIGN.md §2).
//
// Canonical layout. Nodes are numbered in the order the depth-first stream
// (`.oct`) visits them, each node's interior children allocated as one block
// when the node is added: two trees with the same cells and values have equal
// arrays, so operator== compares them exactly.
//
// Thread safety: const member functions may be called concurrently.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/node_block.h"
#include "octex/status.h"

namespace octex {

/// Normal flags (paper §3.5.2): one per axis direction, set on a node where the
/// surface inside it has a normal closest to that direction.
enum NormalFlag : uint8_t {
    kNormalPosX = 1u << 0,
    kNormalNegX = 1u << 1,
    kNormalPosY = 1u << 2,
    kNormalNegY = 1u << 3,
    kNormalPosZ = 1u << 4,
    kNormalNegZ = 1u << 5,
    kNormalAll = 0x3f,
};

/// The flag of the axis direction closest to normal n (ties go to the lower
/// axis); 0 for a zero or non-finite normal.
uint8_t normalFlagFor(const std::array<double, 3>& n);

/// Limits the caller sets on how large a tree may grow while it is built or read.
struct OctreeLimits {
    /// Bytes of node and value arrays (Octree::memoryBytes()) a tree may reach.
    size_t maxMemoryBytes = size_t(16) << 30;
};

/// Counts per depth and bytes in memory.
struct OctreeStats {
    std::array<uint64_t, kMaxDepth + 1> nodesPerDepth{};
    std::array<uint64_t, kMaxDepth + 1> leavesPerDepth{};
    uint64_t nodes = 0, leaves = 0, heldValues = 0, mipValues = 0;
    int deepestLeaf = -1;      ///< depth of the deepest leaf, -1 when there are none
    uint64_t memoryBytes = 0;  ///< Octree::memoryBytes()
};

class OctreeAssembler;

/// A sparse octree texture.
class Octree {
public:
    using NodeIndex = uint32_t;
    static constexpr NodeIndex kRoot = 0;

    /// What is found at a cell: nothing, a leaf, or an interior node.
    struct Location {
        enum class Kind { Empty, Leaf, Node };
        Kind kind = Kind::Empty;
        CellCoord cell;          ///< the cell found (may be shallower than asked: a leaf or empty cell above)
        NodeIndex node = kRoot;  ///< Node: the node itself; Leaf/Empty: the parent node
        int child = -1;          ///< Leaf/Empty: the child index in the parent; -1 for Node
    };

    /// An empty texture: a root node with no children.
    Octree(const ChannelLayout& layout, const RootCube& root, int maxDepth);

    const ChannelLayout& layout() const { return m_layout; }
    const RootCube& root() const { return m_root; }
    /// Declared deepest level: every leaf is at depth 1..maxDepth().
    int maxDepth() const { return m_maxDepth; }
    size_t bytesPerValue() const { return m_bytesPerValue; }

    size_t nodeCount() const { return m_nodes.size(); }
    size_t leafCount() const { return m_leafValues.size() / m_bytesPerValue; }

    uint8_t childMask(NodeIndex n) const { return m_nodes[n].childMask; }
    uint8_t leafMask(NodeIndex n) const { return m_nodes[n].leafMask; }
    /// Children present that are nodes, not leaves.
    uint8_t interiorMask(NodeIndex n) const { return m_nodes[n].childMask & ~m_nodes[n].leafMask; }
    uint8_t normalFlags(NodeIndex n) const { return m_nodes[n].flags & kNormalAll; }
    bool hasHeldValue(NodeIndex n) const { return m_nodes[n].hasHeld(); }
    bool hasMipValue(NodeIndex n) const { return m_nodes[n].hasMip(); }
    /// The held / mip value of node n, or nullptr when it has none.
    const uint8_t* heldValue(NodeIndex n) const {
        return hasHeldValue(n) ? &m_heldValues[n * m_bytesPerValue] : nullptr;
    }
    const uint8_t* mipValue(NodeIndex n) const { return hasMipValue(n) ? &m_mipValues[n * m_bytesPerValue] : nullptr; }

    /// Sets node n's held / mip value (`bytesPerValue()` bytes), allocating the
    /// slot array on first use. Changes no cell, so node numbers stay valid.
    void setHeldValue(NodeIndex n, const uint8_t* value);
    /// Replaces the stored value of a leaf (`bytesPerValue()` bytes). Changes
    /// no cell; calls on different leaves may run concurrently.
    void setLeafValue(uint32_t leaf, const uint8_t* value) {
        std::memcpy(&m_leafValues[size_t(leaf) * m_bytesPerValue], value, m_bytesPerValue);
    }
    void setMipValue(NodeIndex n, const uint8_t* value);
    /// Replaces node n's six normal flags (bits outside kNormalAll are
    /// ignored). Changes no cell or value, so no point look-up.
    void setNormalFlags(NodeIndex n, uint8_t flags);

    /// The node arrays as one block (node 0 the root, no links), for look-ups.
    /// Valid until the tree is changed or destroyed.
    NodeBlock nodeBlock() const;

    /// The node of interior child c of node n. Precondition: bit c of interiorMask(n).
    NodeIndex childNode(NodeIndex n, int c) const { return m_firstChild[n] + rankBelow(interiorMask(n), c); }
    /// The index of leaf child c of node n. Precondition: bit c of leafMask(n).
    uint32_t leafIndex(NodeIndex n, int c) const { return m_firstLeaf[n] + rankBelow(leafMask(n), c); }
    /// The stored value of a leaf, `bytesPerValue()` bytes.
    const uint8_t* leafValue(uint32_t leaf) const { return &m_leafValues[leaf * m_bytesPerValue]; }
    const uint8_t* leafValue(NodeIndex n, int c) const { return leafValue(leafIndex(n, c)); }

    /// Descends from the root toward `target`, stopping at target's depth, at a
    /// leaf or at an empty cell. Precondition: target is a valid cell.
    Location locate(const CellCoord& target) const;
    /// The same for the cell at `depth` holding point p; nothing when p is
    /// outside the root cube. Precondition: 0 <= depth <= kMaxDepth.
    std::optional<Location> locate(const std::array<double, 3>& p, int depth) const;

    /// Visits every node and leaf in depth-first pre-order, children in
    /// child-index order: `visitor.node(NodeIndex, const CellCoord&)` and
    /// `visitor.leaf(NodeIndex parent, int child, const CellCoord&, const uint8_t* value)`.
    template <typename Visitor>
    void visitDepthFirst(Visitor&& visitor) const {
        visitNode(kRoot, CellCoord{}, visitor);
    }

    OctreeStats stats() const;
    /// Bytes the node and value arrays use (their sizes, not their capacities).
    size_t memoryBytes() const;

    /// Same layout, root cube, depth, cells, values and flags.
    bool operator==(const Octree& o) const;
    bool operator!=(const Octree& o) const { return !(*this == o); }

private:
    friend class OctreeAssembler;
    static constexpr uint8_t kHeldBit = NodeHeader::kHeldBit;
    static constexpr uint8_t kMipBit = NodeHeader::kMipBit;

    void setNodeValue(std::vector<uint8_t>& slots, uint8_t bit, NodeIndex n, const uint8_t* value);

    template <typename Visitor>
    void visitNode(NodeIndex n, const CellCoord& cell, Visitor& visitor) const {
        visitor.node(n, cell);
        const uint8_t mask = childMask(n), leaves = leafMask(n);
        for (int c = 0; c < 8; ++c) {
            if (!(mask >> c & 1u)) continue;
            if (leaves >> c & 1u)
                visitor.leaf(n, c, cell.child(c), leafValue(n, c));
            else
                visitNode(childNode(n, c), cell.child(c), visitor);
        }
    }

    ChannelLayout m_layout;
    RootCube m_root;
    int m_maxDepth;
    size_t m_bytesPerValue;
    std::vector<NodeHeader> m_nodes;
    std::vector<uint32_t> m_firstChild;
    std::vector<uint32_t> m_firstLeaf;
    std::vector<uint8_t> m_leafValues;
    std::vector<uint8_t> m_heldValues;  // empty, or one slot per node
    std::vector<uint8_t> m_mipValues;   // empty, or one slot per node
};

/// Builds an Octree from node records given in depth-first pre-order: a node,
/// then (recursively) each of its interior children in child-index order. The
/// `.oct` reader and buildOctree() both use it; the arrays grow as records
/// arrive and never from a count given in advance.
class OctreeAssembler {
public:
    OctreeAssembler(const ChannelLayout& layout, const RootCube& root, int maxDepth, const OctreeLimits& limits = {});

    /// The depth of the node the next record describes (0 for the root).
    int nextDepth() const;

    /// Adds the next node. `leafValues` holds popcount(leafMask) values in
    /// child-index order; `held` and `mip` are one value each, or nullptr.
    /// InvalidData when the record cannot be part of a valid tree (a leaf mask
    /// outside the child mask, children below maxDepth, a node with no
    /// children other than the root, a record after the tree is complete,
    /// normal flags outside the six bits); LimitExceeded past the memory limit.
    Status addNode(uint8_t childMask, uint8_t leafMask, uint8_t normalFlags, const uint8_t* held, const uint8_t* mip,
                   const uint8_t* leafValues);

    /// Whether every node announced by a child mask has been added.
    bool complete() const { return m_started && m_pending.empty(); }

    /// The tree. InvalidData when it is not complete.
    Result<Octree> finish() &&;

private:
    struct PendingRange {
        uint32_t next, end;  // node slots of one node's interior children, not yet filled
        int depth;           // their depth
    };
    Octree m_tree;
    OctreeLimits m_limits;
    bool m_started = false;
    std::vector<PendingRange> m_pending;  // the open levels of the path being filled, root first
};

/// One leaf to build a tree from.
struct LeafSample {
    CellCoord cell;
    std::array<uint8_t, 16> value{};  ///< the first bytesPerValue() bytes are used
    uint8_t normalFlags = 0;          ///< ORed into every node above the leaf
};

/// Builds the tree holding exactly these leaves (any order). Nodes get the OR
/// of the normal flags of the leaves below them and no node values.
/// InvalidArgument for a cell outside 1..maxDepth or out of range, two equal
/// cells, or a cell inside another; LimitExceeded past the memory limit.
Result<Octree> buildOctree(const ChannelLayout& layout, const RootCube& root, int maxDepth,
                           std::vector<LeafSample> samples, const OctreeLimits& limits = {});

}  // namespace octex
