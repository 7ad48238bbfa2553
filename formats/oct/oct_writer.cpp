// writeOct: header, canonical metadata, depth-first node records, checksum trailer.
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

void encodeHeader(const Octree& tree, const OctWriteOptions& options, uint32_t metadataBytes, uint8_t* h) {
    std::memset(h, 0, kHeaderSize);
    container::encodeHeaderStart(kHeaderFormat, tree.layout(), tree.maxDepth(), tree.root(), h);
    h[kOffEncoding] = uint8_t(options.encoding);
    const OctreeStats s = tree.stats();
    le::put<uint64_t>(h + kOffNodeCount, s.nodes);
    le::put<uint64_t>(h + kOffLeafCount, s.leaves);
    le::put<uint64_t>(h + kOffHeldCount, s.heldValues);
    le::put<uint64_t>(h + kOffMipCount, s.mipValues);
    le::put<uint32_t>(h + kOffMetadataBytes, metadataBytes);
}

// Writes node n's record, then its interior children's, depth-first.
Status writeRecords(const Octree& tree, Octree::NodeIndex n, BodyWriter& body) {
    const size_t bpv = tree.bytesPerValue();
    uint8_t record[3 + 10 * 16];
    size_t size = 0;
    record[size++] = tree.childMask(n);
    record[size++] = tree.leafMask(n);
    record[size++] = uint8_t(tree.normalFlags(n) | (tree.hasHeldValue(n) ? kRecordHeld : 0) |
                             (tree.hasMipValue(n) ? kRecordMip : 0));
    const auto append = [&](const uint8_t* value) {
        std::memcpy(record + size, value, bpv);
        size += bpv;
    };
    if (tree.hasHeldValue(n)) append(tree.heldValue(n));
    if (tree.hasMipValue(n)) append(tree.mipValue(n));
    for (int c = 0; c < 8; ++c) {
        if (tree.leafMask(n) >> c & 1u) append(tree.leafValue(n, c));
    }
    OCTEX_RETURN_IF_ERROR(body.write(record, size));
    for (int c = 0; c < 8; ++c) {
        if (tree.interiorMask(n) >> c & 1u) OCTEX_RETURN_IF_ERROR(writeRecords(tree, tree.childNode(n, c), body));
    }
    return Status::ok();
}

}  // namespace

Status writeOct(OutputStream& out, const Octree& tree, const std::string& metadata, const OctWriteOptions& options) {
    OCTEX_RETURN_IF_ERROR(tree.layout().validate());
    if (tree.maxDepth() < 1 || tree.maxDepth() > kMaxDepth)
        return invalidArgument("maximum depth " + std::to_string(tree.maxDepth()) + " is not 1.." +
                               std::to_string(kMaxDepth));
    if (!isValidRootCube(tree.root())) return invalidArgument("root cube is not finite with a positive edge");
    OCTEX_ASSIGN_OR_RETURN(const std::string canonical, canonicalOctMetadata(metadata, tree.layout()));
    if (canonical.size() > kMaxMetadataBytes)
        return invalidArgument("metadata of " + std::to_string(canonical.size()) + " bytes exceeds " +
                               std::to_string(kMaxMetadataBytes));
    if (options.encoding == OctBodyEncoding::Zstd && (options.zstdLevel < 1 || options.zstdLevel > 19))
        return invalidArgument("zstd level " + std::to_string(options.zstdLevel) + " is not 1..19");

    HashingWriter w(out);
    uint8_t header[kHeaderSize];
    encodeHeader(tree, options, uint32_t(canonical.size()), header);
    OCTEX_RETURN_IF_ERROR(w.write(header, sizeof header));
    OCTEX_RETURN_IF_ERROR(w.write(canonical.data(), canonical.size()));

    BodyWriter body(w, options.encoding == OctBodyEncoding::Zstd ? options.zstdLevel : 0);
    OCTEX_RETURN_IF_ERROR(writeRecords(tree, Octree::kRoot, body));
    OCTEX_RETURN_IF_ERROR(body.finish());

    OCTEX_RETURN_IF_ERROR(w.write(container::kEndMark, sizeof container::kEndMark));
    uint8_t checksum[8];
    le::put<uint64_t>(checksum, w.digest());
    OCTEX_RETURN_IF_ERROR(w.writeUnhashed(checksum, sizeof checksum));
    return out.flush();
}

}  // namespace octex
