// The .oct depth-first editing file: streaming reader and writer.
//
// Every byte is specified in formats/oct/SPEC.md. In short: a fixed header
// (magic, version, header size, channel layout, root cube, max depth, counts),
// a UTF-8 JSON metadata object, the node records in depth-first pre-order
// (raw, or one zstd frame), and a trailer holding an XXH3-64 checksum of every
// byte before it. Both directions are sequential and never seek, so pipes
// work. The reader never allocates from a count it read: the tree grows as
// records arrive, under OctReadOptions::limits, and the header's counts are
// only compared with what arrived at the end.
#pragma once

#include <cstdint>
#include <string>

#include "octex/octree.h"
#include "octex/status.h"
#include "octex/stream.h"

namespace octex {

/// The format version this library writes; it reads 1.0 up to this version
/// (and later minor versions, whose additions are skippable by design).
inline constexpr uint16_t kOctVersionMajor = 1;
inline constexpr uint16_t kOctVersionMinor = 0;

/// How the node records are stored.
enum class OctBodyEncoding : uint8_t {
    Raw = 0,   ///< records as they are
    Zstd = 1,  ///< records as one zstd frame
};

/// The header fields as read from a file.
struct OctHeader {
    uint16_t versionMajor = kOctVersionMajor, versionMinor = kOctVersionMinor;
    uint32_t headerSize = 0;  ///< bytes, as stored
    ChannelLayout layout;
    RootCube root;
    int maxDepth = 0;
    OctBodyEncoding encoding = OctBodyEncoding::Raw;
    uint64_t nodeCount = 0, leafCount = 0, heldCount = 0, mipCount = 0;
    uint32_t metadataBytes = 0;
};

/// A texture as stored in a file.
struct OctFile {
    OctHeader header;
    /// The metadata object as compact JSON text with sorted keys (SPEC.md §4).
    std::string metadata;
    Octree tree;
    uint64_t fileBytes = 0;  ///< bytes read, trailer included
    uint64_t checksum = 0;   ///< the trailer's XXH3-64, verified
};

struct OctWriteOptions {
    OctBodyEncoding encoding = OctBodyEncoding::Raw;
    int zstdLevel = 9;  ///< 1..19 when encoding is Zstd
};

/// The largest metadata block the writer writes, and the reader's default limit.
inline constexpr uint32_t kMaxMetadataBytes = 16u << 20;

struct OctReadOptions {
    OctreeLimits limits;                            ///< bounds the tree the file may grow
    uint32_t maxMetadataBytes = kMaxMetadataBytes;  ///< bounds the JSON block
};

/// Writes `tree` with `metadata` (a JSON object, any key order and spacing;
/// it is written compact with sorted keys, and its "layout" member is set from
/// the tree's channel layout, so that it always agrees with the header).
/// Same tree and metadata, same bytes. InvalidArgument when metadata is not a
/// JSON object (or nests deeper than 64 levels, or exceeds kMaxMetadataBytes),
/// or the tree's layout, depth or root cube is invalid; the stream's error
/// when a write fails.
Status writeOct(OutputStream& out, const Octree& tree, const std::string& metadata,
                const OctWriteOptions& options = {});

/// Reads a whole .oct stream and verifies it: structure, counts, checksum,
/// and that nothing follows the trailer. InvalidData for a malformed, corrupt
/// or truncated stream (the message names the part and byte offset),
/// Unsupported for a newer major version, LimitExceeded past options.limits,
/// the stream's error when a read fails.
Result<OctFile> readOct(InputStream& in, const OctReadOptions& options = {});

}  // namespace octex
