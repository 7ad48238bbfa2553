// A read-only view of node arrays: what a look-up walks (DESIGN.md §2, §3).
//
// The in-memory Octree is one block. A render file (.octr) is many: the top
// of the tree and one block per tile, each decoded into these arrays when it
// is loaded (paper §3.6: "expanded back up to the two pointer form when
// reading"). A block's node 0 is its root. Interior children of a node are
// consecutive nodes starting at firstChild, its leaves consecutive values
// starting at firstLeaf, both in child-index order; a child is found with a
// popcount of the mask below it.
//
// Links. In a block whose nodes at depth `linkDepth` have their interior
// children in other blocks (the top of a tiled file), `firstChild + rank` of
// such a node is not a node of this block but the number of the block whose
// root is that child (resolved through NodeSession::linked, lookup.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace octex {

/// The masks and flags of one node: 3 bytes.
struct NodeHeader {
    /// Bits of `flags`: six normal flags (NormalFlag, octree.h), then whether
    /// the node has a held value and whether it has a mip value. In the blocks
    /// a look-up reads, the mip bit says more: that minification may use the
    /// value (mip.h, minifiableNodes); a .octr stores every node's mip value
    /// in its slot whether the bit is set or not.
    static constexpr uint8_t kHeldBit = 1u << 6;
    static constexpr uint8_t kMipBit = 1u << 7;

    uint8_t childMask = 0, leafMask = 0, flags = 0;

    uint8_t interiorMask() const { return uint8_t(childMask & ~leafMask); }
    bool hasHeld() const { return (flags & kHeldBit) != 0; }
    bool hasMip() const { return (flags & kMipBit) != 0; }
    bool operator==(const NodeHeader& o) const {
        return childMask == o.childMask && leafMask == o.leafMask && flags == o.flags;
    }
};
static_assert(sizeof(NodeHeader) == 3, "NodeHeader is three bytes");

/// Set bits of each byte value: a table, since the generic x86-64 target has
/// no popcount instruction and the look-up ranks children at every level.
struct BitCounts {
    uint8_t of[256];
    constexpr BitCounts() : of() {
        for (int m = 0; m < 256; ++m) of[m] = uint8_t((m & 1) + of[m >> 1]);
    }
};
inline constexpr BitCounts kBitCounts{};

/// How many set bits of `mask` lie below bit c.
inline uint32_t rankBelow(uint8_t mask, int c) { return kBitCounts.of[mask & ((1u << c) - 1u)]; }

/// Node arrays the caller keeps alive.
struct NodeBlock {
    const NodeHeader* nodes = nullptr;
    const uint32_t* firstChild = nullptr;
    const uint32_t* firstLeaf = nullptr;
    const uint8_t* leafValues = nullptr;  ///< bytesPerValue bytes per leaf
    const uint8_t* heldValues = nullptr;  ///< one slot per node, or nullptr when no node has one
    const uint8_t* mipValues = nullptr;   ///< one slot per node, or nullptr when no node has one
    size_t nodeCount = 0;
    size_t bytesPerValue = 0;
    int rootDepth = 0;   ///< depth of node 0 in the whole tree
    int linkDepth = -1;  ///< depth whose nodes' interior children are other blocks; -1: none
    /// No leaf and no held value of this block lies at a depth shallower than
    /// this; with links, nor do the roots of the linked blocks (it is at most
    /// linkDepth + 1). A look-up need not look for colour among the children
    /// of this block's nodes above it. 0: unknown (look everywhere).
    int colourDepth = 0;

    /// Node or link number of interior child c of node n (precondition: bit c of its interior mask).
    uint32_t child(uint32_t n, int c) const { return firstChild[n] + rankBelow(nodes[n].interiorMask(), c); }
    /// Value of leaf child c of node n (precondition: bit c of its leaf mask).
    const uint8_t* leaf(uint32_t n, int c) const {
        return leafValues + size_t(firstLeaf[n] + rankBelow(nodes[n].leafMask, c)) * bytesPerValue;
    }
    /// The held value of node n, or nullptr.
    const uint8_t* held(uint32_t n) const {
        return nodes[n].hasHeld() ? heldValues + size_t(n) * bytesPerValue : nullptr;
    }
    /// The mip value of node n, or nullptr.
    const uint8_t* mip(uint32_t n) const { return nodes[n].hasMip() ? mipValues + size_t(n) * bytesPerValue : nullptr; }
};

}  // namespace octex
