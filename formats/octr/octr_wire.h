// The .octr wire layout: the header fields after the shared start
// (../io/header_start.h), index and tile offsets of formats/octr/SPEC.md (internal).
#pragma once

#include <cstddef>
#include <cstdint>

#include "../io/header_start.h"
#include "octex/octr_file.h"

namespace octex::octrwire {

/// SPEC.md §8: the trailer, the end mark and the directory's checksum.
inline constexpr size_t kTrailerSize = 16;

/// Header size written by this version (2.1: 128 bytes and the extension of
/// SPEC.md §3), and the fewest bytes a reader accepts (2.0's).
inline constexpr uint32_t kHeaderSize = 136;
inline constexpr uint32_t kMinHeaderSize = 128;

/// Byte offsets of the .octr header's own fields (SPEC.md §3); bytes 0-21 and
/// 24-55 are the shared start (container::Offset).
enum Offset : size_t {
    kOffTileDepth = 22,
    kOffLeafDepth = 23,
    kOffNodeCount = 56,
    kOffLeafCount = 64,
    kOffHeldCount = 72,
    kOffMipCount = 80,
    kOffTileCount = 88,
    kOffMetadataBytes = 92,
    kOffIndexOffset = 96,
    kOffTilesOffset = 104,
    kOffTilesBytes = 112,
    kOffReserved1 = 120,
    // The extension of 2.1 (SPEC.md §3): readers of 2.0 skip it.
    kOffColourDepth = 128,
    kOffReserved2 = 129,  // 7 bytes
};

/// What tells a .octr header from a .oct one (SPEC.md §3).
inline constexpr container::HeaderFormat kHeaderFormat{container::kOctrMagic,
                                                       container::kOctMagic,
                                                       "not an .octr file (bad magic number)",
                                                       "this is an .oct editing file, not an .octr render file",
                                                       kOctrVersionMajor,
                                                       kOctrVersionMinor,
                                                       kHeaderSize,
                                                       kMinHeaderSize};

/// SPEC.md §6: one index entry.
inline constexpr size_t kIndexEntrySize = 32;
enum IndexOffset : size_t {
    kIdxOffset = 0,
    kIdxStoredBytes = 8,
    kIdxDecodedBytes = 12,
    kIdxEncoding = 16,
    kIdxReserved = 17,  // 7 bytes
    kIdxChecksum = 24,
};

/// SPEC.md §7: the tile's own header, then nodes_per_level[levels].
inline constexpr size_t kTileHeaderSize = 16;
enum TileOffset : size_t {
    kTileRootDepth = 0,
    kTileLevels = 1,
    kTileReserved = 2,  // u16
    kTileNodeCount = 4,
    kTileLeafCount = 8,
    kTileHeldCount = 12,
};

/// Nodes per block of prefix counts, and the u32 counts each block stores.
inline constexpr uint32_t kPrefixBlock = 32;
inline constexpr size_t kPrefixFields = 3;

}  // namespace octex::octrwire
