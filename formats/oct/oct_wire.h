// The .oct wire layout: the header fields of formats/oct/SPEC.md §3 after the
// shared start (../io/header_start.h), and the record flags (internal).
#pragma once

#include <cstddef>
#include <cstdint>

#include "../io/header_start.h"
#include "octex/oct_file.h"

namespace octex::octwire {

/// Header size written by this version; readers need at least this many bytes.
inline constexpr uint32_t kHeaderSize = 96;

/// Byte offsets of the .oct header's own fields (SPEC.md §3); bytes 0-21 and
/// 24-55 are the shared start (container::Offset).
enum Offset : size_t {
    kOffEncoding = 22,
    kOffReserved0 = 23,
    kOffNodeCount = 56,
    kOffLeafCount = 64,
    kOffHeldCount = 72,
    kOffMipCount = 80,
    kOffMetadataBytes = 88,
    kOffReserved1 = 92,
};

/// What tells a .oct header from a .octr one (SPEC.md §3.1-§3.3).
inline constexpr container::HeaderFormat kHeaderFormat{container::kOctMagic,
                                                       container::kOctrMagic,
                                                       "not an .oct file (bad magic number)",
                                                       "this is an .octr render file, not an .oct editing file",
                                                       kOctVersionMajor,
                                                       kOctVersionMinor,
                                                       kHeaderSize,
                                                       kHeaderSize};

/// Node record flags byte: bits 0-5 normal flags, then:
inline constexpr uint8_t kRecordHeld = 1u << 6;
inline constexpr uint8_t kRecordMip = 1u << 7;

}  // namespace octex::octwire
