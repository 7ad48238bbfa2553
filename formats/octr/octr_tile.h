// One .octr tile: built breadth-first from an Octree, stored raw or as zstd,
// and decoded back into a verified node block (SPEC.md §7) (internal).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "octex/node_block.h"
#include "octex/octr_file.h"
#include "octex/octree.h"
#include "octex/status.h"

namespace octex::octr {

/// The decoded bytes of the subtree of `root` (at `rootDepth`), breadth-first,
/// at most `levelLimit` levels of nodes. The interior children of the last
/// level allowed (tile 0's links) are appended to `linkRoots` when given.
/// A node's flags bit 7 is set where `valid` (one entry per node of the tree)
/// says so (SPEC.md §7.3). Precondition: every node has a mip value.
std::vector<uint8_t> encodeTile(const Octree& tree, const std::vector<bool>& valid, Octree::NodeIndex root,
                                int rootDepth, int levelLimit, std::vector<Octree::NodeIndex>* linkRoots);

/// Stores decoded tile bytes: an index entry (offset left 0) and the stored bytes.
/// InvalidArgument when the tile exceeds 2^32 - 1 bytes; Internal when zstd fails.
Status storeTile(std::vector<uint8_t> decoded, bool compress, int zstdLevel, OctrTileEntry& entry,
                 std::vector<uint8_t>& stored);

/// What a tile must be, from the header and index (SPEC.md §7.3).
struct TileShape {
    bool top = false;   ///< tile 0
    int rootDepth = 0;  ///< 0 for tile 0, else the tile depth
    int tileDepth = 1;
    int maxDepth = 1;
    size_t bytesPerValue = 1;
    uint32_t links = 0;      ///< tile 0: the number of other tiles
    int leafDepth = 0;       ///< the depth of every leaf, or 0: any
    bool heldValues = true;  ///< whether nodes may have held values
    int colourDepth = 0;     ///< no leaf or held value above this depth, or 0: anywhere
    /// A 1.x file: flags bit 7 must be set (T12), and validity is derived
    /// from the normal flags (SPEC.md §7.3).
    bool derivesValidity = false;
    uint32_t maxTileBytes = 0;
};

/// A verified tile in the two-pointer form a look-up walks.
struct DecodedTile {
    std::vector<uint8_t> bytes;  ///< decoded tile: the mip and leaf values point into it
    std::vector<NodeHeader> headers;
    std::vector<uint32_t> firstChild, firstLeaf;
    std::vector<uint8_t> heldSlots;  ///< one slot per node, or empty when no node has a held value
    NodeBlock block;
    OctrTileInfo info;
    /// Bytes this tile holds in memory.
    size_t memoryBytes() const;
};

/// Verifies the stored bytes (entry.storedBytes of them, as read from the
/// file; a raw tile keeps the buffer) against the entry's checksum, decodes
/// them and verifies the tile's structure. InvalidData naming the fault
/// (without the tile number, which the caller adds); LimitExceeded past
/// maxTileBytes.
Result<std::shared_ptr<const DecodedTile>> decodeTile(std::vector<uint8_t> stored, const OctrTileEntry& entry,
                                                      const TileShape& shape);

}  // namespace octex::octr
