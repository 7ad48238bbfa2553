// writeOctr: tiles built in memory (in parallel), then header, metadata, index, tiles, trailer.
#include <tbb/parallel_for.h>

#include <cstring>

#include "../io/hashed_io.h"
#include "../io/little_endian.h"
#include "../oct/oct_metadata.h"
#include "octex/lookup.h"
#include "octex/octr_file.h"
#include "octr_tile.h"
#include "octr_wire.h"

namespace octex {

using namespace octrwire;

int chooseOctrTileDepth(const Octree& tree) {
    const OctreeStats s = tree.stats();
    int best = 1;
    for (int t = 1; t <= tree.maxDepth(); ++t) {
        const uint64_t tiles = 1 + s.nodesPerDepth[size_t(t)];
        if (s.leaves <= kOctrAutoTileLeaves * tiles) return t;
        if (tiles > 1 + s.nodesPerDepth[size_t(best)]) best = t;
    }
    return best;
}

namespace {

void encodeHeader(const Octree& tree, int tileDepth, uint32_t tileCount, uint32_t metadataBytes, uint64_t tilesBytes,
                  uint8_t* h) {
    std::memset(h, 0, kHeaderSize);
    container::encodeHeaderStart(kHeaderFormat, tree.layout(), tree.maxDepth(), tree.root(), h);
    h[kOffTileDepth] = uint8_t(tileDepth);
    const OctreeStats s = tree.stats();
    int depths = 0;
    for (int d = 1; d <= tree.maxDepth(); ++d)
        if (s.leavesPerDepth[size_t(d)] > 0) {
            h[kOffLeafDepth] = uint8_t(d);
            ++depths;
        }
    if (depths != 1) h[kOffLeafDepth] = 0;
    h[kOffColourDepth] = uint8_t(colourDepthOf(tree));  // SPEC §3: 0 when no depth qualifies
    le::put<uint64_t>(h + kOffNodeCount, s.nodes);
    le::put<uint64_t>(h + kOffLeafCount, s.leaves);
    le::put<uint64_t>(h + kOffHeldCount, s.heldValues);
    le::put<uint64_t>(h + kOffMipCount, s.mipValues);
    le::put<uint32_t>(h + kOffTileCount, tileCount);
    le::put<uint32_t>(h + kOffMetadataBytes, metadataBytes);
    const uint64_t indexOffset = uint64_t(kHeaderSize) + metadataBytes;
    le::put<uint64_t>(h + kOffIndexOffset, indexOffset);
    le::put<uint64_t>(h + kOffTilesOffset, indexOffset + kIndexEntrySize * uint64_t(tileCount));
    le::put<uint64_t>(h + kOffTilesBytes, tilesBytes);
}

void encodeEntry(const OctrTileEntry& e, uint8_t* p) {
    std::memset(p, 0, kIndexEntrySize);
    le::put<uint64_t>(p + kIdxOffset, e.offset);
    le::put<uint32_t>(p + kIdxStoredBytes, e.storedBytes);
    le::put<uint32_t>(p + kIdxDecodedBytes, e.decodedBytes);
    p[kIdxEncoding] = uint8_t(e.encoding);
    le::put<uint64_t>(p + kIdxChecksum, e.checksum);
}

}  // namespace

Status writeOctr(OutputStream& out, const Octree& tree, const std::string& metadata, const OctrWriteOptions& options) {
    OCTEX_RETURN_IF_ERROR(tree.layout().validate());
    if (tree.maxDepth() < 1 || tree.maxDepth() > kMaxDepth)
        return invalidArgument("maximum depth " + std::to_string(tree.maxDepth()) + " is not 1.." +
                               std::to_string(kMaxDepth));
    if (!isValidRootCube(tree.root())) return invalidArgument("root cube is not finite with a positive edge");
    if (options.tileDepth < 0 || options.tileDepth > tree.maxDepth())
        return invalidArgument("tile depth " + std::to_string(options.tileDepth) + " is not 1.." +
                               std::to_string(tree.maxDepth()) + " (or 0: automatic)");
    if (options.compress && (options.zstdLevel < 1 || options.zstdLevel > 19))
        return invalidArgument("zstd level " + std::to_string(options.zstdLevel) + " is not 1..19");
    for (size_t n = 0; n < tree.nodeCount(); ++n)
        if (!tree.hasMipValue(Octree::NodeIndex(n)))
            return invalidArgument("node " + std::to_string(n) +
                                   " has no mip value: a render file needs one on every node (compute them first)");
    if (options.validity && options.validity->valid.size() != tree.nodeCount())
        return invalidArgument("validity for " + std::to_string(options.validity->valid.size()) +
                               " nodes, the tree has " + std::to_string(tree.nodeCount()));
    // SPEC §7.3: flags bit 7 is the validity for minification.
    Minifiability computed;
    if (!options.validity) computed = minifiableNodes(tree, kDefaultBleedTolerance);
    const std::vector<bool>& valid = (options.validity ? *options.validity : computed).valid;
    OCTEX_ASSIGN_OR_RETURN(const std::string canonical, canonicalOctMetadata(metadata, tree.layout()));
    if (canonical.size() > kMaxMetadataBytes)
        return invalidArgument("metadata of " + std::to_string(canonical.size()) + " bytes exceeds " +
                               std::to_string(kMaxMetadataBytes));
    const int tileDepth = options.tileDepth > 0 ? options.tileDepth : chooseOctrTileDepth(tree);

    // Tile 0 (the top) names the roots of the other tiles, in breadth-first order.
    std::vector<Octree::NodeIndex> roots;
    std::vector<uint8_t> top = octr::encodeTile(tree, valid, Octree::kRoot, 0, tileDepth, &roots);
    if (roots.size() >= UINT32_MAX) return invalidArgument("too many tiles; choose a shallower tile depth");
    const size_t tileCount = 1 + roots.size();
    std::vector<OctrTileEntry> entries(tileCount);
    std::vector<std::vector<uint8_t>> stored(tileCount);
    std::vector<Status> status(tileCount);
    tbb::parallel_for(size_t(0), tileCount, [&](size_t t) {
        std::vector<uint8_t> bytes =
            t == 0 ? std::move(top) : octr::encodeTile(tree, valid, roots[t - 1], tileDepth, kMaxDepth, nullptr);
        status[t] = octr::storeTile(std::move(bytes), options.compress, options.zstdLevel, entries[t], stored[t]);
    });
    for (const Status& s : status) OCTEX_RETURN_IF_ERROR(s);

    const uint64_t tilesOffset = uint64_t(kHeaderSize) + canonical.size() + kIndexEntrySize * uint64_t(tileCount);
    uint64_t offset = tilesOffset;
    for (OctrTileEntry& e : entries) {
        e.offset = offset;
        offset += e.storedBytes;
    }

    HashingWriter w(out);
    uint8_t header[kHeaderSize];
    encodeHeader(tree, tileDepth, uint32_t(tileCount), uint32_t(canonical.size()), offset - tilesOffset, header);
    OCTEX_RETURN_IF_ERROR(w.write(header, sizeof header));
    OCTEX_RETURN_IF_ERROR(w.write(canonical.data(), canonical.size()));
    std::vector<uint8_t> index(kIndexEntrySize * tileCount);
    for (size_t t = 0; t < tileCount; ++t) encodeEntry(entries[t], &index[kIndexEntrySize * t]);
    OCTEX_RETURN_IF_ERROR(w.write(index.data(), index.size()));
    uint8_t trailer[kTrailerSize];
    std::memcpy(trailer, container::kEndMark, 8);
    le::put<uint64_t>(trailer + 8, w.digest());  // the directory: header, metadata, index
    for (const std::vector<uint8_t>& bytes : stored) OCTEX_RETURN_IF_ERROR(w.writeUnhashed(bytes.data(), bytes.size()));
    OCTEX_RETURN_IF_ERROR(w.writeUnhashed(trailer, sizeof trailer));
    return out.flush();
}

}  // namespace octex
