// readOct: parses and verifies a .oct stream, growing the tree as records arrive.
#include <cmath>
#include <cstring>

#include "../io/body_codec.h"
#include "../io/hashed_io.h"
#include "../io/little_endian.h"
#include "oct_metadata.h"
#include "oct_wire.h"
#include "octex/oct_file.h"

namespace octex {

namespace {

using namespace octwire;

std::string versionString(uint16_t major, uint16_t minor) {
    return std::to_string(major) + "." + std::to_string(minor);
}

// SPEC.md §3: reads the fixed header and skips fields of later minor versions.
Result<OctHeader> readHeader(HashingReader& r) {
    uint8_t h[kHeaderSize];
    OCTEX_RETURN_IF_ERROR(r.readExact(h, 8, "magic number"));
    if (std::memcmp(h, kMagic, 8) != 0) {
        if (std::memcmp(h, kRenderMagic, 8) == 0)
            return invalidData("this is an .octr render file, not an .oct editing file");
        return invalidData("not an .oct file (bad magic number)");
    }
    OCTEX_RETURN_IF_ERROR(r.readExact(h + 8, 8, "header"));
    OctHeader hd;
    hd.versionMajor = le::get<uint16_t>(h + kOffVersionMajor);
    hd.versionMinor = le::get<uint16_t>(h + kOffVersionMinor);
    hd.headerSize = le::get<uint32_t>(h + kOffHeaderSize);
    if (hd.versionMajor == 0) return invalidData("format version 0 does not exist");
    if (hd.versionMajor > kOctVersionMajor)
        return unsupported("format version " + versionString(hd.versionMajor, hd.versionMinor) +
                                       " is not readable by this octex (reads 1.x up to " +
                                       versionString(kOctVersionMajor, kOctVersionMinor) + ")");
    if (hd.headerSize < kHeaderSize || hd.headerSize > kMaxHeaderSize)
        return invalidData("header size " + std::to_string(hd.headerSize) + " is not " +
                           std::to_string(kHeaderSize) + ".." + std::to_string(kMaxHeaderSize));
    OCTEX_RETURN_IF_ERROR(r.readExact(h + 16, kHeaderSize - 16, "header"));
    for (uint32_t skip = hd.headerSize - kHeaderSize; skip > 0;) {
        uint8_t scratch[256];
        const uint32_t n = std::min<uint32_t>(skip, sizeof scratch);
        OCTEX_RETURN_IF_ERROR(r.readExact(scratch, n, "header"));
        skip -= n;
    }

    hd.layout.channels = h[kOffChannels];
    hd.layout.type = SampleType(h[kOffSampleType]);
    hd.layout.space = ColorSpace(h[kOffColorSpace]);
    hd.layout.role = Role(h[kOffRole]);
    if (h[kOffChannelFlags] & ~kChannelFlagAlpha)
        return invalidData("channel flags use undefined bits");
    hd.layout.hasAlpha = (h[kOffChannelFlags] & kChannelFlagAlpha) != 0;
    const Status layoutOk = hd.layout.validate();
    if (!layoutOk) return invalidData("header: " + layoutOk.message());
    hd.maxDepth = h[kOffMaxDepth];
    if (hd.maxDepth < 1 || hd.maxDepth > kMaxDepth)
        return invalidData("header: maximum depth " + std::to_string(hd.maxDepth) + " is not 1.." +
                           std::to_string(kMaxDepth));
    if (h[kOffEncoding] > uint8_t(OctBodyEncoding::Zstd))
        return invalidData("header: body encoding " + std::to_string(h[kOffEncoding]) + " is unknown");
    hd.encoding = OctBodyEncoding(h[kOffEncoding]);
    if (h[kOffReserved0] != 0 || le::get<uint32_t>(h + kOffReserved1) != 0)
        return invalidData("header: reserved fields are not zero");
    for (int a = 0; a < 3; ++a) hd.root.origin[a] = le::get<double>(h + kOffRootOrigin + 8 * a);
    hd.root.edge = le::get<double>(h + kOffRootEdge);
    if (!isValidRootCube(hd.root)) return invalidData("header: root cube is not finite with a positive edge");
    hd.nodeCount = le::get<uint64_t>(h + kOffNodeCount);
    hd.leafCount = le::get<uint64_t>(h + kOffLeafCount);
    hd.heldCount = le::get<uint64_t>(h + kOffHeldCount);
    hd.mipCount = le::get<uint64_t>(h + kOffMipCount);
    hd.metadataBytes = le::get<uint32_t>(h + kOffMetadataBytes);
    return hd;
}

// SPEC.md §4: the metadata block, read in chunks so a lying length fails at the end of the stream.
Result<std::string> readMetadata(HashingReader& r, uint32_t bytes, uint32_t limit) {
    if (bytes > limit)
        return limitExceeded("metadata of " + std::to_string(bytes) +
                                         " bytes exceeds the limit of " + std::to_string(limit));
    std::string text;
    while (text.size() < bytes) {
        const size_t n = std::min<size_t>(bytes - text.size(), 64 * 1024);
        const size_t at = text.size();
        text.resize(at + n);
        OCTEX_RETURN_IF_ERROR(r.readExact(&text[at], n, "metadata"));
    }
    return text;
}

// SPEC.md §5: node records in depth-first pre-order, until the tree is complete.
Status readRecords(BodyReader& body, OctreeAssembler& assembler, size_t bpv) {
    uint8_t values[10 * 16];
    for (uint64_t record = 0; !assembler.complete(); ++record) {
        uint8_t head[3];
        OCTEX_RETURN_IF_ERROR(body.readExact(head, 3, "node records"));
        const uint8_t childMask = head[0], leafMask = head[1], flags = head[2];
        const uint8_t* held = flags & kRecordHeld ? values : nullptr;
        const uint8_t* mip = flags & kRecordMip ? values + (held ? bpv : 0) : nullptr;
        const size_t nodeValues = (held ? 1 : 0) + (mip ? 1 : 0);
        const size_t count = nodeValues + size_t(__builtin_popcount(leafMask));
        OCTEX_RETURN_IF_ERROR(body.readExact(values, count * bpv, "node records"));
        const Status added = assembler.addNode(childMask, leafMask, flags & kNormalAll, held, mip,
                                               values + nodeValues * bpv);
        if (!added) return added.withContext("node record " + std::to_string(record));
    }
    return body.finish();
}

Status checkCount(const char* what, uint64_t header, uint64_t actual) {
    if (header == actual) return Status::ok();
    return invalidData(std::string("header says ") + std::to_string(header) + " " + what +
                       ", the body holds " + std::to_string(actual));
}

}  // namespace

Result<OctFile> readOct(InputStream& in, const OctReadOptions& options) {
    HashingReader r(in);
    OCTEX_ASSIGN_OR_RETURN(OctHeader header, readHeader(r));
    OCTEX_ASSIGN_OR_RETURN(std::string metadata, readMetadata(r, header.metadataBytes, options.maxMetadataBytes));

    OctreeAssembler assembler(header.layout, header.root, header.maxDepth, options.limits);
    BodyReader body(r, header.encoding == OctBodyEncoding::Zstd);
    OCTEX_RETURN_IF_ERROR(readRecords(body, assembler, header.layout.bytesPerValue()));

    // SPEC.md §6: the trailer.
    uint8_t mark[8], stored[8];
    OCTEX_RETURN_IF_ERROR(r.readExact(mark, 8, "trailer"));
    if (std::memcmp(mark, kEndMark, 8) != 0)
        return invalidData("no end mark after the last node record (byte " +
                           std::to_string(r.offset() - 8) + ")");
    const uint64_t computed = r.digest();
    OCTEX_RETURN_IF_ERROR(r.readExactUnhashed(stored, 8, "trailer"));
    if (le::get<uint64_t>(stored) != computed) return invalidData("checksum mismatch: the file is corrupt");
    OCTEX_ASSIGN_OR_RETURN(const HashingReader::Span rest, r.available());
    if (rest.size != 0) return invalidData("unexpected bytes after the trailer");

    OCTEX_RETURN_IF_ERROR(checkOctMetadata(metadata, header.layout));
    OCTEX_ASSIGN_OR_RETURN(Octree tree, std::move(assembler).finish());
    const OctreeStats s = tree.stats();
    OCTEX_RETURN_IF_ERROR(checkCount("nodes", header.nodeCount, s.nodes));
    OCTEX_RETURN_IF_ERROR(checkCount("leaves", header.leafCount, s.leaves));
    OCTEX_RETURN_IF_ERROR(checkCount("held values", header.heldCount, s.heldValues));
    OCTEX_RETURN_IF_ERROR(checkCount("mip values", header.mipCount, s.mipValues));
    return OctFile{header, std::move(metadata), std::move(tree), r.offset(), computed};
}

}  // namespace octex
