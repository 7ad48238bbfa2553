// The .oct wire layout: magic numbers and header offsets of formats/oct/SPEC.md (internal).
#pragma once

#include <cstddef>
#include <cstdint>

namespace octex::octwire {

/// SPEC.md §3: 0x89 'O' 'C' 'T' '\r' '\n' 0x1A '\n'.
inline constexpr uint8_t kMagic[8] = {0x89, 'O', 'C', 'T', '\r', '\n', 0x1A, '\n'};
/// The render file's magic, recognised only to name it in an error.
inline constexpr uint8_t kRenderMagic[8] = {0x89, 'O', 'C', 'T', 'R', '\r', '\n', 0x1A};
/// SPEC.md §6: the trailer's end mark.
inline constexpr uint8_t kEndMark[8] = {0x89, 'E', 'N', 'D', '\r', '\n', 0x1A, '\n'};

/// Header size written by this version; readers need at least this many bytes.
inline constexpr uint32_t kHeaderSize = 96;
/// Largest header a reader accepts (later minor versions may append fields).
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
    kOffEncoding = 22,
    kOffReserved0 = 23,
    kOffRootOrigin = 24,
    kOffRootEdge = 48,
    kOffNodeCount = 56,
    kOffLeafCount = 64,
    kOffHeldCount = 72,
    kOffMipCount = 80,
    kOffMetadataBytes = 88,
    kOffReserved1 = 92,
};

/// Channel flags byte.
inline constexpr uint8_t kChannelFlagAlpha = 1u << 0;
/// Node record flags byte: bits 0-5 normal flags, then:
inline constexpr uint8_t kRecordHeld = 1u << 6;
inline constexpr uint8_t kRecordMip = 1u << 7;

}  // namespace octex::octwire
