// The start both container headers share (internal): magic, version, header
// size, channel layout, maximum depth (bytes 0-21) and root cube (bytes 24-55),
// the same bytes in .oct (formats/oct/SPEC.md §3) and .octr (formats/octr/SPEC.md
// §3). Each format adds its own fields at bytes 22-23 and from byte 56 on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/status.h"

namespace octex::container {

/// The editing file's magic: 0x89 'O' 'C' 'T' '\r' '\n' 0x1A '\n'.
inline constexpr uint8_t kOctMagic[8] = {0x89, 'O', 'C', 'T', '\r', '\n', 0x1A, '\n'};
/// The render file's magic: 0x89 'O' 'C' 'T' 'R' '\r' '\n' 0x1A.
inline constexpr uint8_t kOctrMagic[8] = {0x89, 'O', 'C', 'T', 'R', '\r', '\n', 0x1A};
/// Both trailers' end mark.
inline constexpr uint8_t kEndMark[8] = {0x89, 'E', 'N', 'D', '\r', '\n', 0x1A, '\n'};

/// The largest header either reader accepts (later minor versions may append fields).
inline constexpr uint32_t kMaxHeaderSize = 4096;

/// Byte offsets of the shared fields.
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
    kOffRootOrigin = 24,
    kOffRootEdge = 48,
};

/// Channel flags byte: bit 0, the last channel is alpha; the others undefined.
inline constexpr uint8_t kChannelFlagAlpha = 1u << 0;

/// What tells one format's header from the other's.
struct HeaderFormat {
    const uint8_t (&magic)[8];
    const uint8_t (&otherMagic)[8];       ///< the other format's, recognised to name it
    const char* badMagic;                 ///< "not an .oct file (bad magic number)"
    const char* otherFormat;              ///< "this is an .octr render file, not an .oct editing file"
    uint16_t versionMajor, versionMinor;  ///< the version this library writes and reads up to
    uint32_t headerSize;                  ///< the bytes this version writes
    uint32_t minHeaderSize;               ///< the fewest a reader accepts (the first version's of the major)
};

/// The shared fields as read.
struct HeaderStart {
    uint16_t versionMajor = 0, versionMinor = 0;
    uint32_t headerSize = 0;
    ChannelLayout layout;
    int maxDepth = 0;
    RootCube root;
};

/// Copies the shared fields into a format's header struct (OctHeader,
/// OctrHeader), whose members of the same names hold them.
template <typename FormatHeader>
void copyHeaderStart(const HeaderStart& start, FormatHeader& header) {
    header.versionMajor = start.versionMajor;
    header.versionMinor = start.versionMinor;
    header.headerSize = start.headerSize;
    header.layout = start.layout;
    header.root = start.root;
    header.maxDepth = start.maxDepth;
}

/// Writes the shared fields of `format`'s header (its magic, version and
/// header size; then `layout`, `maxDepth`, `root`) into `header`, which holds
/// format.headerSize bytes zeroed by the caller, who writes the rest.
void encodeHeaderStart(const HeaderFormat& format, const ChannelLayout& layout, int maxDepth, const RootCube& root,
                       uint8_t* header);

/// Where decodeHeaderStart reads the header from: a buffer, or a stream read
/// as far as the decoder asks (so a stream that is not the format is refused
/// after its first 8 bytes).
class HeaderBytes {
public:
    virtual ~HeaderBytes() = default;
    /// Makes the first n bytes (n <= kMaxHeaderSize) readable at data(), or
    /// fails: InvalidData "truncated ..." naming `what` ("magic number", "header").
    virtual Status need(size_t n, const char* what) = 0;
    virtual const uint8_t* data() const = 0;
};

/// Decodes and checks the shared fields, in the order both SPECs' validation
/// rules give (.oct V1-V12, .octr R1-R11): the magic (naming the other format
/// when it is its magic), the version (InvalidData for major 0, Unsupported
/// naming both versions for a newer major), the header size
/// (format.minHeaderSize..kMaxHeaderSize), the whole header readable, the
/// channel flags and layout, the maximum depth (1..kMaxDepth), then
/// `formatFields` on the header (the format's own bytes 22-23 and reserved
/// fields, which its SPEC checks before the root cube), then the root cube.
/// Messages name the field; the caller names the file.
Status decodeHeaderStart(HeaderBytes& bytes, const HeaderFormat& format, HeaderStart& start,
                         const std::function<Status(const uint8_t* header)>& formatFields);

}  // namespace octex::container
