// readOct: parses and verifies a .oct stream, growing the tree as records arrive,
// in the order of SPEC §7 (its rules are named V1-V33 in the comments).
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

/// The header as read from the stream, as far as decodeHeaderStart asks.
class StreamHeader final : public container::HeaderBytes {
public:
    explicit StreamHeader(HashingReader& r) : m_reader(r) {}
    Status need(size_t n, const char* what) override {
        if (n > m_have) {
            OCTEX_RETURN_IF_ERROR(m_reader.readExact(m_bytes + m_have, n - m_have, what));
            m_have = n;
        }
        return Status::ok();
    }
    const uint8_t* data() const override { return m_bytes; }

private:
    HashingReader& m_reader;
    uint8_t m_bytes[container::kMaxHeaderSize];
    size_t m_have = 0;
};

// SPEC §3: the fixed header, with the fields of later minor versions skipped
// (SPEC §3.3); its rules are SPEC §7's V1-V12.
Result<OctHeader> readHeader(HashingReader& r) {
    StreamHeader bytes(r);
    container::HeaderStart start;
    OctHeader hd;
    OCTEX_RETURN_IF_ERROR(container::decodeHeaderStart(bytes, kHeaderFormat, start, [&](const uint8_t* h) {
        // SPEC §7 V10: the body encoding; V11: the reserved bytes.
        if (h[kOffEncoding] > uint8_t(OctBodyEncoding::Zstd))
            return invalidData("header: body encoding " + std::to_string(h[kOffEncoding]) + " is unknown");
        hd.encoding = OctBodyEncoding(h[kOffEncoding]);
        if (h[kOffReserved0] != 0 || le::get<uint32_t>(h + kOffReserved1) != 0)
            return invalidData("header: reserved fields are not zero");
        return Status::ok();
    }));
    container::copyHeaderStart(start, hd);
    const uint8_t* h = bytes.data();
    hd.nodeCount = le::get<uint64_t>(h + kOffNodeCount);
    hd.leafCount = le::get<uint64_t>(h + kOffLeafCount);
    hd.heldCount = le::get<uint64_t>(h + kOffHeldCount);
    hd.mipCount = le::get<uint64_t>(h + kOffMipCount);
    hd.metadataBytes = le::get<uint32_t>(h + kOffMetadataBytes);
    return hd;
}

// SPEC §4: the metadata block, read in chunks so a lying length fails at the end of the stream
// (SPEC §4.5, SPEC §7 V13-V14).
Result<std::string> readMetadata(HashingReader& r, uint32_t bytes, uint32_t limit) {
    if (bytes > limit)
        return limitExceeded("metadata of " + std::to_string(bytes) + " bytes exceeds the limit of " +
                             std::to_string(limit));
    std::string text;
    while (text.size() < bytes) {
        const size_t n = std::min<size_t>(bytes - text.size(), 64 * 1024);
        const size_t at = text.size();
        text.resize(at + n);
        OCTEX_RETURN_IF_ERROR(r.readExact(&text[at], n, "metadata"));
    }
    return text;
}

// SPEC §5: node records (SPEC §5.3) in depth-first pre-order, until the tree is complete
// (SPEC §5.4); the assembler checks SPEC §5.5's structure rules (SPEC §7 V15-V23).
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
        const Status added =
            assembler.addNode(childMask, leafMask, flags & kNormalAll, held, mip, values + nodeValues * bpv);
        if (!added) return added.withContext("node record " + std::to_string(record));
    }
    return body.finish();
}

Status checkCount(const char* what, uint64_t header, uint64_t actual) {
    if (header == actual) return Status::ok();
    return invalidData(std::string("header says ") + std::to_string(header) + " " + what + ", the body holds " +
                       std::to_string(actual));
}

}  // namespace

Result<OctFile> readOct(InputStream& in, const OctReadOptions& options) {
    HashingReader r(in);
    OCTEX_ASSIGN_OR_RETURN(OctHeader header, readHeader(r));
    OCTEX_ASSIGN_OR_RETURN(std::string metadata, readMetadata(r, header.metadataBytes, options.maxMetadataBytes));

    OctreeAssembler assembler(header.layout, header.root, header.maxDepth, options.limits);
    BodyReader body(r, header.encoding == OctBodyEncoding::Zstd);
    OCTEX_RETURN_IF_ERROR(readRecords(body, assembler, header.layout.bytesPerValue()));

    // SPEC §6: the trailer (SPEC §7 V24-V27).
    uint8_t mark[8], stored[8];
    OCTEX_RETURN_IF_ERROR(r.readExact(mark, 8, "trailer"));
    if (std::memcmp(mark, container::kEndMark, 8) != 0)
        return invalidData("no end mark after the last node record (byte " + std::to_string(r.offset() - 8) + ")");
    const uint64_t computed = r.digest();
    OCTEX_RETURN_IF_ERROR(r.readExactUnhashed(stored, 8, "trailer"));
    if (le::get<uint64_t>(stored) != computed) return invalidData("checksum mismatch: the file is corrupt");
    OCTEX_ASSIGN_OR_RETURN(const HashingReader::Span rest, r.available());
    if (rest.size != 0) return invalidData("unexpected bytes after the trailer");

    // SPEC §7 V28-V29: the metadata's content (SPEC §4.3), once the checksum holds.
    OCTEX_RETURN_IF_ERROR(checkOctMetadata(metadata, header.layout));
    OCTEX_ASSIGN_OR_RETURN(Octree tree, std::move(assembler).finish());
    // SPEC §7 V30-V33: the header's counts (SPEC §3.4), checked last.
    const OctreeStats s = tree.stats();
    OCTEX_RETURN_IF_ERROR(checkCount("nodes", header.nodeCount, s.nodes));
    OCTEX_RETURN_IF_ERROR(checkCount("leaves", header.leafCount, s.leaves));
    OCTEX_RETURN_IF_ERROR(checkCount("held values", header.heldCount, s.heldValues));
    OCTEX_RETURN_IF_ERROR(checkCount("mip values", header.mipCount, s.mipValues));
    return OctFile{header, std::move(metadata), std::move(tree), r.offset(), computed};
}

}  // namespace octex
