// The directory of a .octr file: header, metadata, tile index and trailer, verified
// at open in the order of SPEC §9 (its rules are named R1-R26 in the comments).
#include <xxhash.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "../io/little_endian.h"
#include "../oct/oct_metadata.h"
#include "octr_file_impl.h"
#include "octr_wire.h"

namespace octex {

using namespace octrwire;

namespace {

std::string str(uint64_t v) { return std::to_string(v); }

/// The header in the first `available` bytes of the file.
class BufferedHeader final : public container::HeaderBytes {
public:
    BufferedHeader(const uint8_t* d, uint64_t available) : m_data(d), m_available(available) {}
    Status need(size_t n, const char* what) override {
        if (n > m_available) return invalidData(std::string("truncated in the ") + what);
        return Status::ok();
    }
    const uint8_t* data() const override { return m_data; }

private:
    const uint8_t* m_data;
    uint64_t m_available;
};

}  // namespace

// SPEC §9.1: the header's rules R1-R16 but the file's size (checkFileSize).
Status parseOctrHeader(const uint8_t* d, uint64_t available, const OctrReadOptions& options, OctrHeader& hd) {
    BufferedHeader bytes(d, available);
    container::HeaderStart start;
    OCTEX_RETURN_IF_ERROR(container::decodeHeaderStart(bytes, kHeaderFormat, start, [&](const uint8_t* h) {
        // SPEC §9.1 R9: the tile depth; R10: the leaf depth and the reserved bytes.
        hd.tileDepth = h[kOffTileDepth];
        if (hd.tileDepth < 1 || hd.tileDepth > start.maxDepth)
            return invalidData("header: tile depth " + str(uint64_t(hd.tileDepth)) + " is not 1.." +
                               str(uint64_t(start.maxDepth)));
        hd.leafDepth = h[kOffLeafDepth];
        if (hd.leafDepth > start.maxDepth)
            return invalidData("header: leaf depth " + str(uint64_t(hd.leafDepth)) + " is over the maximum depth");
        if (le::get<uint64_t>(h + kOffReserved1) != 0) return invalidData("header: reserved fields are not zero");
        // SPEC §9.1 R17: the extension of 2.1.
        if (start.versionMajor == 2 && start.versionMinor >= 1) {
            if (start.headerSize < kHeaderSize)
                return invalidData("header: a 2." + str(start.versionMinor) + " header holds at least " +
                                   str(kHeaderSize) + " bytes, not " + str(start.headerSize));
            hd.colourDepth = h[kOffColourDepth];
            if (hd.colourDepth > start.maxDepth)
                return invalidData("header: colour depth " + str(uint64_t(hd.colourDepth)) +
                                   " is over the maximum depth");
            for (size_t b = kOffReserved2; b < kHeaderSize; ++b)
                if (h[b] != 0) return invalidData("header: reserved fields are not zero");
        }
        return Status::ok();
    }));
    container::copyHeaderStart(start, hd);
    hd.nodeCount = le::get<uint64_t>(d + kOffNodeCount);
    hd.leafCount = le::get<uint64_t>(d + kOffLeafCount);
    hd.heldCount = le::get<uint64_t>(d + kOffHeldCount);
    hd.mipCount = le::get<uint64_t>(d + kOffMipCount);
    hd.tileCount = le::get<uint32_t>(d + kOffTileCount);
    hd.metadataBytes = le::get<uint32_t>(d + kOffMetadataBytes);
    hd.indexOffset = le::get<uint64_t>(d + kOffIndexOffset);
    hd.tilesOffset = le::get<uint64_t>(d + kOffTilesOffset);
    hd.tilesBytes = le::get<uint64_t>(d + kOffTilesBytes);
    // SPEC §9.1 R12 (limit), R13-R16: the metadata's size, the tiles, the offsets, the counts.
    if (hd.metadataBytes > options.maxMetadataBytes)
        return limitExceeded("metadata of " + str(hd.metadataBytes) + " bytes exceeds the limit of " +
                             str(options.maxMetadataBytes));
    if (hd.tileCount == 0) return invalidData("header: the tile count is 0");
    if (hd.indexOffset != uint64_t(hd.headerSize) + hd.metadataBytes)
        return invalidData("header: the index offset is not the end of the metadata");
    if (hd.tilesOffset != hd.indexOffset + kIndexEntrySize * uint64_t(hd.tileCount))
        return invalidData("header: the tiles offset is not the end of the index");
    if (hd.mipCount != hd.nodeCount) return invalidData("header: not every node has a mip value");
    if (hd.heldCount > hd.nodeCount) return invalidData("header: more held values than nodes");
    if (hd.tilesBytes > UINT64_MAX - hd.tilesOffset - kTrailerSize)
        return invalidData("header: the tiles' size is impossible");
    return Status::ok();
}

uint64_t octrFileBytes(const OctrHeader& hd) { return hd.tilesOffset + hd.tilesBytes + kTrailerSize; }

namespace {

// SPEC §9.1 R16-R17: the file must end exactly after the tiles and the trailer.
Status checkFileSize(const OctrHeader& hd, uint64_t size) {
    const uint64_t expected = octrFileBytes(hd);
    if (size < expected) return invalidData("truncated: " + str(size) + " bytes, the header says " + str(expected));
    if (size > expected) return invalidData("unexpected bytes after the trailer");
    return Status::ok();
}

// SPEC §6: the index entries, contiguous tiles in order (SPEC §9.3 R22-R26).
Status parseIndex(const uint8_t* d, const OctrHeader& hd, const OctrReadOptions& options,
                  std::vector<OctrTileEntry>& tiles) {
    tiles.resize(hd.tileCount);  // bounded: the index lies inside the file (checkFileSize)
    uint64_t offset = hd.tilesOffset;
    for (uint32_t t = 0; t < hd.tileCount; ++t) {
        const uint8_t* p = d + hd.indexOffset + kIndexEntrySize * t;
        OctrTileEntry& e = tiles[t];
        const std::string what = "index entry of tile " + str(t) + ": ";
        e.offset = le::get<uint64_t>(p + kIdxOffset);
        e.storedBytes = le::get<uint32_t>(p + kIdxStoredBytes);
        e.decodedBytes = le::get<uint32_t>(p + kIdxDecodedBytes);
        e.checksum = le::get<uint64_t>(p + kIdxChecksum);
        if (p[kIdxEncoding] > uint8_t(OctrTileEncoding::Zstd)) return invalidData(what + "unknown encoding");
        e.encoding = OctrTileEncoding(p[kIdxEncoding]);
        if (std::any_of(p + kIdxReserved, p + kIdxChecksum, [](uint8_t b) { return b != 0; }))
            return invalidData(what + "reserved bytes are not zero");
        if (e.offset != offset) return invalidData(what + "the tile does not follow the previous one");
        if (e.storedBytes > hd.tilesOffset + hd.tilesBytes - offset)
            return invalidData(what + "the tile ends past the tiles");
        if (e.encoding == OctrTileEncoding::Raw && e.decodedBytes != e.storedBytes)
            return invalidData(what + "a raw tile whose decoded size differs from its stored size");
        if (e.decodedBytes > options.maxTileBytes)
            return limitExceeded(what + "decodes to " + str(e.decodedBytes) + " bytes, over the limit of " +
                                 str(options.maxTileBytes));
        offset += e.storedBytes;
    }
    if (offset != hd.tilesOffset + hd.tilesBytes) return invalidData("the tiles do not fill the tiles' size");
    return Status::ok();
}

}  // namespace

Status openOctrDirectory(OctrFile::Impl& f) {
    std::vector<uint8_t> head(size_t(std::min<uint64_t>(f.size, container::kMaxHeaderSize)));
    OCTEX_RETURN_IF_ERROR(f.readAt(0, head.size(), head.data()).withContext("header"));
    OCTEX_RETURN_IF_ERROR(parseOctrHeader(head.data(), head.size(), f.options, f.header));
    const OctrHeader& hd = f.header;
    OCTEX_RETURN_IF_ERROR(checkFileSize(hd, f.size));
    // The directory (header, metadata, index) lies inside the file, as checked.
    std::vector<uint8_t> directory(size_t(hd.tilesOffset));
    OCTEX_RETURN_IF_ERROR(f.readAt(0, directory.size(), directory.data()).withContext("directory"));
    // SPEC §8: the trailer after the tiles; its checksum covers the directory (SPEC §9.2 R18-R19).
    uint8_t trailer[kTrailerSize];
    OCTEX_RETURN_IF_ERROR(f.readAt(hd.tilesOffset + hd.tilesBytes, kTrailerSize, trailer).withContext("trailer"));
    if (std::memcmp(trailer, container::kEndMark, 8) != 0) return invalidData("no end mark after the last tile");
    f.checksum = le::get<uint64_t>(trailer + 8);
    if (XXH3_64bits(directory.data(), directory.size()) != f.checksum)
        return invalidData("checksum mismatch: the file's directory is corrupt");
    f.metadata.assign(reinterpret_cast<const char*>(directory.data()) + hd.headerSize, hd.metadataBytes);
    // SPEC §9.2 R20-R21: the metadata (SPEC §4).
    OCTEX_RETURN_IF_ERROR(checkOctMetadata(f.metadata, hd.layout));
    // SPEC §9.3: the index.
    OCTEX_RETURN_IF_ERROR(parseIndex(directory.data(), hd, f.options, f.tiles));
    f.info.layout = hd.layout;
    f.info.root = hd.root;
    f.info.maxDepth = hd.maxDepth;
    f.info.hasHeldValues = hd.heldCount > 0;
    f.info.leafDepth = hd.leafDepth > 0 ? hd.leafDepth : -1;
    f.info.colourDepth = hd.colourDepth;
    // SPEC §9.4: tile 0, checked at open.
    OCTEX_ASSIGN_OR_RETURN(f.top, f.decode(0));
    f.cache = std::make_unique<octr::TileCache>(hd.tileCount, f.options.cacheBytes);
    return Status::ok();
}

}  // namespace octex
