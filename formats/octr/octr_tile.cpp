// .octr tiles: breadth-first encoding, storage (raw or zstd), and verified decoding.
#include "octr_tile.h"

#include <xxhash.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "../io/little_endian.h"
#include "octex/mip.h"
#include "octr_wire.h"

namespace octex::octr {

using namespace octrwire;

namespace {

constexpr uint32_t kZstdFrameMagic = 0xFD2FB528u;

uint64_t prefixBlocks(uint64_t nodes) { return (nodes + kPrefixBlock - 1) / kPrefixBlock; }

// SPEC §7.1: the decoded size of a tile with these counts.
uint64_t tileBytes(uint64_t levels, uint64_t nodes, uint64_t leaves, uint64_t held, uint64_t bpv) {
    return kTileHeaderSize + 4 * levels + 3 * nodes + 4 * kPrefixFields * prefixBlocks(nodes) +
           bpv * (nodes + held + leaves);
}

std::string str(uint64_t v) { return std::to_string(v); }

}  // namespace

std::vector<uint8_t> encodeTile(const Octree& tree, const std::vector<bool>& valid, Octree::NodeIndex root,
                                int rootDepth, int levelLimit, std::vector<Octree::NodeIndex>* linkRoots) {
    // Breadth-first order: each level is the interior children of the one above, in order.
    std::vector<Octree::NodeIndex> order{root};
    std::vector<uint32_t> perLevel;
    size_t levelStart = 0;
    while (levelStart < order.size()) {
        const size_t levelEnd = order.size();
        perLevel.push_back(uint32_t(levelEnd - levelStart));
        const bool last = int(perLevel.size()) == levelLimit;
        for (size_t i = levelStart; i < levelEnd; ++i) {
            const Octree::NodeIndex n = order[i];
            for (int c = 0; c < 8; ++c) {
                if (!(tree.interiorMask(n) >> c & 1u)) continue;
                if (last) {
                    if (linkRoots) linkRoots->push_back(tree.childNode(n, c));
                } else {
                    order.push_back(tree.childNode(n, c));
                }
            }
        }
        levelStart = levelEnd;
    }

    const size_t bpv = tree.bytesPerValue();
    uint64_t leaves = 0, held = 0;
    for (const Octree::NodeIndex n : order) {
        leaves += uint64_t(__builtin_popcount(tree.leafMask(n)));
        held += tree.hasHeldValue(n) ? 1 : 0;
    }
    const uint64_t nodes = order.size();
    std::vector<uint8_t> out(tileBytes(perLevel.size(), nodes, leaves, held, bpv));
    uint8_t* p = out.data();
    p[kTileRootDepth] = uint8_t(rootDepth);
    p[kTileLevels] = uint8_t(perLevel.size());
    le::put<uint32_t>(p + kTileNodeCount, uint32_t(nodes));
    le::put<uint32_t>(p + kTileLeafCount, uint32_t(leaves));
    le::put<uint32_t>(p + kTileHeldCount, uint32_t(held));
    p += kTileHeaderSize;
    for (const uint32_t count : perLevel) {
        le::put<uint32_t>(p, count);
        p += 4;
    }
    for (const Octree::NodeIndex n : order) {
        *p++ = tree.childMask(n);
        *p++ = tree.leafMask(n);
        *p++ = uint8_t(tree.normalFlags(n) | (tree.hasHeldValue(n) ? NodeHeader::kHeldBit : 0) |
                       (valid[n] ? NodeHeader::kMipBit : 0));
    }
    uint32_t interiorBefore = 0, leavesBefore = 0, heldBefore = 0;
    for (size_t i = 0; i < order.size(); ++i) {
        const Octree::NodeIndex n = order[i];
        if (i % kPrefixBlock == 0) {
            le::put<uint32_t>(p, interiorBefore);
            le::put<uint32_t>(p + 4, leavesBefore);
            le::put<uint32_t>(p + 8, heldBefore);
            p += 4 * kPrefixFields;
        }
        interiorBefore += uint32_t(__builtin_popcount(tree.interiorMask(n)));
        leavesBefore += uint32_t(__builtin_popcount(tree.leafMask(n)));
        heldBefore += tree.hasHeldValue(n) ? 1 : 0;
    }
    for (const Octree::NodeIndex n : order) {
        std::memcpy(p, tree.mipValue(n), bpv);
        p += bpv;
    }
    for (const Octree::NodeIndex n : order) {
        if (!tree.hasHeldValue(n)) continue;
        std::memcpy(p, tree.heldValue(n), bpv);
        p += bpv;
    }
    for (const Octree::NodeIndex n : order) {
        for (int c = 0; c < 8; ++c) {
            if (!(tree.leafMask(n) >> c & 1u)) continue;
            std::memcpy(p, tree.leafValue(n, c), bpv);
            p += bpv;
        }
    }
    return out;
}

Status storeTile(std::vector<uint8_t> decoded, bool compress, int zstdLevel, OctrTileEntry& entry,
                 std::vector<uint8_t>& stored) {
    if (decoded.size() > UINT32_MAX)
        return invalidArgument("a tile of " + str(decoded.size()) +
                               " bytes exceeds the format's 4 GiB per tile; choose a deeper tile depth");
    entry.decodedBytes = uint32_t(decoded.size());
    if (compress) {
        stored.resize(ZSTD_compressBound(decoded.size()));
        ZSTD_CCtx* cctx = ZSTD_createCCtx();
        if (!cctx) return internalError("zstd: cannot create a compression context");
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, zstdLevel);
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 0);  // the index checksums the tile
        const size_t n = ZSTD_compress2(cctx, stored.data(), stored.size(), decoded.data(), decoded.size());
        ZSTD_freeCCtx(cctx);
        if (ZSTD_isError(n)) return internalError(std::string("zstd: ") + ZSTD_getErrorName(n));
        stored.resize(n);
        if (stored.size() > UINT32_MAX) return invalidArgument("a compressed tile exceeds 4 GiB");
        entry.encoding = OctrTileEncoding::Zstd;
    } else {
        stored = std::move(decoded);
        entry.encoding = OctrTileEncoding::Raw;
    }
    entry.storedBytes = uint32_t(stored.size());
    entry.checksum = XXH3_64bits(stored.data(), stored.size());
    return Status::ok();
}

size_t DecodedTile::memoryBytes() const {
    return sizeof(DecodedTile) + bytes.size() + sizeof(NodeHeader) * headers.size() +
           4 * (firstChild.size() + firstLeaf.size()) + heldSlots.size();
}

namespace {

Status decodeStored(std::vector<uint8_t>&& storedBytes, const OctrTileEntry& entry, std::vector<uint8_t>& out) {
    if (entry.encoding == OctrTileEncoding::Raw) {
        out = std::move(storedBytes);
        return Status::ok();
    }
    const uint8_t* stored = storedBytes.data();
    // SPEC §9.4 T2: exactly one zstd frame (no skippable frames), decoding to exactly decodedBytes.
    if (entry.storedBytes < 4 || le::get<uint32_t>(stored) != kZstdFrameMagic) return invalidData("not a zstd frame");
    const size_t frame = ZSTD_findFrameCompressedSize(stored, entry.storedBytes);
    if (ZSTD_isError(frame) || frame != entry.storedBytes) return invalidData("not exactly one zstd frame");
    out.resize(entry.decodedBytes);
    ZSTD_DCtx* dctx = ZSTD_createDCtx();
    if (!dctx) return internalError("zstd: cannot create a decompression context");
    const size_t n = ZSTD_decompressDCtx(dctx, out.data(), out.size(), stored, entry.storedBytes);
    ZSTD_freeDCtx(dctx);
    if (ZSTD_isError(n)) return invalidData(std::string("corrupt zstd frame: ") + ZSTD_getErrorName(n));
    if (n != entry.decodedBytes)
        return invalidData("the zstd frame decodes to " + str(n) + " bytes, the index says " + str(entry.decodedBytes));
    return Status::ok();
}

// SPEC §7.3: checks the decoded bytes (SPEC §9.4 T3-T18) and builds the two-pointer form.
Status buildTile(const TileShape& s, DecodedTile& t) {
    const std::vector<uint8_t>& b = t.bytes;
    // SPEC §9.4 T3-T6: the tile's own header (SPEC §7).
    if (b.size() < kTileHeaderSize) return invalidData("shorter than a tile header");
    const int rootDepth = b[kTileRootDepth], levels = b[kTileLevels];
    if (rootDepth != s.rootDepth)
        return invalidData("root depth " + str(uint64_t(rootDepth)) + ", wanted " + str(uint64_t(s.rootDepth)));
    const int maxLevels = s.top ? s.tileDepth : s.maxDepth - s.tileDepth;
    if (levels < 1 || levels > maxLevels)
        return invalidData("holds " + str(uint64_t(levels)) + " levels of nodes, not 1.." + str(uint64_t(maxLevels)));
    if (le::get<uint16_t>(b.data() + kTileReserved) != 0) return invalidData("reserved field is not zero");
    const uint64_t nodes = le::get<uint32_t>(b.data() + kTileNodeCount);
    const uint64_t leaves = le::get<uint32_t>(b.data() + kTileLeafCount);
    const uint64_t held = le::get<uint32_t>(b.data() + kTileHeldCount);
    const uint64_t bpv = s.bytesPerValue;
    // SPEC §9.4 T7: the size the counts give (SPEC §7.1).
    if (tileBytes(uint64_t(levels), nodes, leaves, held, bpv) != b.size())
        return invalidData("its counts need " + str(tileBytes(uint64_t(levels), nodes, leaves, held, bpv)) +
                           " bytes, it has " + str(b.size()));
    const uint8_t* perLevel = b.data() + kTileHeaderSize;
    const uint8_t* records = perLevel + 4 * size_t(levels);
    t.headers.resize(nodes);
    std::memcpy(t.headers.data(), records, 3 * nodes);
    NodeHeader* headers = t.headers.data();
    const uint8_t* prefix = records + 3 * nodes;
    const uint8_t* mips = prefix + 4 * kPrefixFields * prefixBlocks(nodes);
    const uint8_t* heldValues = mips + bpv * nodes;
    const uint8_t* leafValues = heldValues + bpv * held;

    t.firstChild.resize(nodes);
    t.firstLeaf.resize(nodes);
    t.info.rootDepth = rootDepth;
    t.info.nodes = nodes;
    t.info.leaves = leaves;
    t.info.held = held;
    uint64_t n = 0, interiorBefore = 0, leavesBefore = 0, heldBefore = 0, levelSum = 0;
    for (int level = 0; level < levels; ++level) {
        // SPEC §9.4 T8: the nodes per level.
        const uint64_t count = le::get<uint32_t>(perLevel + 4 * size_t(level));
        if (count == 0 || (level == 0 && count != 1))
            return invalidData("level " + str(uint64_t(level)) + " holds " + str(count) + " nodes");
        levelSum += count;
        if (levelSum > nodes) return invalidData("its levels hold more nodes than its node count");
        const int depth = rootDepth + level;
        const bool links = s.top && depth == s.tileDepth - 1;
        uint64_t children = 0, levelLeaves = 0, levelHeld = 0, levelInvalid = 0;
        for (const uint64_t end = n + count; n < end; ++n) {
            NodeHeader& h = headers[n];
            // SPEC §9.4 T9: the prefix counts (SPEC §7.4); T10-T13, T17-T19: the node's record (SPEC §7.3).
            if (n % kPrefixBlock == 0) {
                const uint8_t* q = prefix + 4 * kPrefixFields * (n / kPrefixBlock);
                if (le::get<uint32_t>(q) != interiorBefore || le::get<uint32_t>(q + 4) != leavesBefore ||
                    le::get<uint32_t>(q + 8) != heldBefore)
                    return invalidData("prefix counts of node " + str(n) + " disagree with the masks");
            }
            if (h.leafMask & ~h.childMask) return invalidData("node " + str(n) + ": leaf mask outside its child mask");
            if (h.childMask == 0 && !(s.top && n == 0)) return invalidData("node " + str(n) + " has no children");
            if (s.derivesValidity) {
                // SPEC §7.3: a 1.x file sets bit 7 on every node (T12); valid unless the flags oppose.
                if (!h.hasMip()) return invalidData("node " + str(n) + " has no mip value");
                if (hasOpposingNormals(h.flags)) h.flags &= uint8_t(~NodeHeader::kMipBit);
            }
            if (h.hasHeld() && !s.heldValues)
                return invalidData("node " + str(n) + " has a held value, the header says none has");
            if (h.hasHeld() && depth < s.colourDepth)
                return invalidData("node " + str(n) + " has a held value at depth " + str(uint64_t(depth)) +
                                   ", the header says none lies above depth " + str(uint64_t(s.colourDepth)));
            if (h.leafMask && depth + 1 < s.colourDepth)
                return invalidData("node " + str(n) + " has leaves at depth " + str(uint64_t(depth + 1)) +
                                   ", the header says none lies above depth " + str(uint64_t(s.colourDepth)));
            if (h.leafMask && s.leafDepth && depth + 1 != s.leafDepth)
                return invalidData("node " + str(n) + " has leaves at depth " + str(uint64_t(depth + 1)) +
                                   ", the header says every leaf is at depth " + str(uint64_t(s.leafDepth)));
            const uint32_t interior = uint32_t(__builtin_popcount(h.interiorMask()));
            if (interior && depth + 1 >= s.maxDepth)
                return invalidData("node " + str(n) + " has children below the maximum depth");
            const uint64_t firstChild = 1 + interiorBefore;
            t.firstChild[n] = uint32_t(links ? firstChild - nodes : firstChild);
            t.firstLeaf[n] = uint32_t(leavesBefore);
            children += interior;
            levelLeaves += uint32_t(__builtin_popcount(h.leafMask));
            levelHeld += h.hasHeld() ? 1 : 0;
            levelInvalid += h.hasMip() ? 0 : 1;
            interiorBefore += interior;
            leavesBefore += uint32_t(__builtin_popcount(h.leafMask));
            heldBefore += h.hasHeld() ? 1 : 0;
        }
        t.info.nodesPerLevel.push_back(uint32_t(count));
        t.info.leavesPerLevel.push_back(uint32_t(levelLeaves));
        t.info.heldPerLevel.push_back(uint32_t(levelHeld));
        t.info.invalidPerLevel.push_back(uint32_t(levelInvalid));
        const bool lastLevel = level + 1 == levels;
        const uint64_t wanted = lastLevel ? 0 : le::get<uint32_t>(perLevel + 4 * size_t(level + 1));
        // SPEC §9.4 T14, T15: each level's interior children are the next level (SPEC §7.5: or the links).
        if (links) {  // the last level of tile 0, since levels <= tileDepth
            if (children != s.links)
                return invalidData("links to " + str(children) + " tiles, the index lists " + str(s.links));
        } else if (children != wanted) {
            return invalidData("level " + str(uint64_t(level)) + " has " + str(children) +
                               " interior children, the next level holds " + str(wanted) + " nodes");
        }
    }
    if (s.top && levels < s.tileDepth && s.links != 0)
        return invalidData("links to no tile, the index lists " + str(uint64_t(s.links)));
    // SPEC §9.4 T8, T16: the tile's counts.
    if (levelSum != nodes) return invalidData("its levels hold " + str(levelSum) + " nodes, not " + str(nodes));
    if (leavesBefore != leaves) return invalidData("holds " + str(leavesBefore) + " leaves, not " + str(leaves));
    if (heldBefore != held) return invalidData("holds " + str(heldBefore) + " held values, not " + str(held));

    if (held > 0) {
        t.heldSlots.assign(nodes * bpv, 0);
        uint64_t k = 0;
        for (uint64_t i = 0; i < nodes; ++i)
            if (headers[i].hasHeld()) std::memcpy(&t.heldSlots[i * bpv], heldValues + bpv * k++, bpv);
    }
    NodeBlock& blk = t.block;
    blk.nodes = headers;
    blk.firstChild = t.firstChild.data();
    blk.firstLeaf = t.firstLeaf.data();
    blk.leafValues = leafValues;
    blk.heldValues = held > 0 ? t.heldSlots.data() : nullptr;
    blk.mipValues = mips;
    blk.nodeCount = nodes;
    blk.bytesPerValue = bpv;
    blk.rootDepth = rootDepth;
    blk.linkDepth = s.top ? s.tileDepth - 1 : -1;
    // The shallowest leaf or held value (a tile below tile 0 holds its root's
    // whole subtree); tile 0 knows nothing of its linked tiles' roots.
    int colourDepth = kMaxDepth + 1;
    for (size_t level = t.info.nodesPerLevel.size(); level-- > 0;) {
        if (t.info.leavesPerLevel[level] > 0) colourDepth = rootDepth + int(level) + 1;
        if (t.info.heldPerLevel[level] > 0) colourDepth = rootDepth + int(level);
    }
    if (s.top && s.links > 0) colourDepth = std::min(colourDepth, s.tileDepth);
    blk.colourDepth = colourDepth;
    return Status::ok();
}

}  // namespace

Result<std::shared_ptr<const DecodedTile>> decodeTile(std::vector<uint8_t> stored, const OctrTileEntry& entry,
                                                      const TileShape& shape) {
    // SPEC §9.4 T1: the stored bytes' checksum, before anything is decoded.
    if (XXH3_64bits(stored.data(), stored.size()) != entry.checksum) return invalidData("checksum mismatch");
    if (entry.decodedBytes > shape.maxTileBytes)
        return limitExceeded("decodes to " + str(entry.decodedBytes) + " bytes, over the limit of " +
                             str(shape.maxTileBytes));
    auto tile = std::make_shared<DecodedTile>();
    OCTEX_RETURN_IF_ERROR(decodeStored(std::move(stored), entry, tile->bytes));
    OCTEX_RETURN_IF_ERROR(buildTile(shape, *tile));
    return std::shared_ptr<const DecodedTile>(std::move(tile));
}

}  // namespace octex::octr
