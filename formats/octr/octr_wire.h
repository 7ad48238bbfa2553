// The .octr wire layout: header, index and tile offsets of formats/octr/SPEC.md (internal).
#pragma once

#include <cstddef>
#include <cstdint>

namespace octex::octrwire {

/// SPEC.md §3: 0x89 'O' 'C' 'T' 'R' '\r' '\n' 0x1A (the same as octwire::kRenderMagic).
inline constexpr uint8_t kMagic[8] = {0x89, 'O', 'C', 'T', 'R', '\r', '\n', 0x1A};
/// The editing file's magic, recognised only to name it in an error.
inline constexpr uint8_t kEditMagic[8] = {0x89, 'O', 'C', 'T', '\r', '\n', 0x1A, '\n'};
/// SPEC.md §8: the trailer's end mark (the same as .oct's).
inline constexpr uint8_t kEndMark[8] = {0x89, 'E', 'N', 'D', '\r', '\n', 0x1A, '\n'};
inline constexpr size_t kTrailerSize = 16;

/// Header size written by this version, and the largest a reader accepts.
inline constexpr uint32_t kHeaderSize = 128;
inline constexpr uint32_t kMaxHeaderSize = 4096;

/// Byte offsets of the header fields (SPEC.md §3).
enum Offset : size_t {
    kOffMagic = 0,
    kOffVersionMajor = 8,
    kOffVersionMinor = 10,
    kOffHeaderSize = 12,
    kOffChannels = 16,
    kOffSampleType = 17,
    kOffColorSpace = 18,
    kOffRole = 19,
    kOffChannelFlags = 20,
    kOffMaxDepth = 21,
    kOffTileDepth = 22,
    kOffLeafDepth = 23,
    kOffRootOrigin = 24,
    kOffRootEdge = 48,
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
};

inline constexpr uint8_t kChannelFlagAlpha = 1u << 0;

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
