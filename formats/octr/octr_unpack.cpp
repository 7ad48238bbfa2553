// Whole-file passes over an OctrFile: per-tile info, verifying every tile, and
// rebuilding the canonical Octree (for oct-pack --unpack).
#include <tbb/parallel_for.h>

#include "octr_file_impl.h"

namespace octex {

namespace {

Status checkCount(const char* what, uint64_t header, uint64_t actual) {
    if (header == actual) return Status::ok();
    return invalidData(std::string("header says ") + std::to_string(header) + " " + what + ", the tiles hold " +
                       std::to_string(actual));
}

// SPEC §9.5 W1: the tiles together hold the header's counts.
Status checkTotals(const OctrHeader& h, uint64_t nodes, uint64_t leaves, uint64_t held) {
    OCTEX_RETURN_IF_ERROR(checkCount("nodes", h.nodeCount, nodes));
    OCTEX_RETURN_IF_ERROR(checkCount("leaves", h.leafCount, leaves));
    return checkCount("held values", h.heldCount, held);
}

// Adds node n of `block` and, depth-first, its subtree to the assembler,
// decoding the tiles that tile 0's links lead to, in order.
struct Rebuild {
    const OctrFile::Impl& file;
    OctreeAssembler& assembler;
    uint64_t nodes = 0, leaves = 0, held = 0;

    Status node(const NodeBlock& b, uint32_t n) {
        const NodeHeader& h = b.nodes[n];
        const uint8_t* values = b.leafValues + size_t(b.firstLeaf[n]) * b.bytesPerValue;
        // SPEC §7.3: every node's slot holds its mip value, whatever bit 7 (validity) says.
        const uint8_t* mip = b.mipValues + size_t(n) * b.bytesPerValue;
        OCTEX_RETURN_IF_ERROR(assembler.addNode(h.childMask, h.leafMask, h.flags & kNormalAll, b.held(n), mip, values));
        for (int c = 0; c < 8; ++c) {
            if (!(h.interiorMask() >> c & 1u)) continue;
            if (b.linkDepth >= 0 && n >= linkLevelStart) {
                OCTEX_RETURN_IF_ERROR(tile(b.child(n, c) + 1));
            } else {
                OCTEX_RETURN_IF_ERROR(node(b, b.child(n, c)));
            }
        }
        return Status::ok();
    }

    Status tile(uint32_t number) {
        OCTEX_ASSIGN_OR_RETURN(const std::shared_ptr<const octr::DecodedTile> t, file.decode(number));
        nodes += t->info.nodes;
        leaves += t->info.leaves;
        held += t->info.held;
        return node(t->block, 0);
    }

    // The first node of tile 0 at the link depth (its interior children are
    // tiles); past the end when tile 0 does not reach that depth.
    uint32_t linkLevelStart = UINT32_MAX;
};

}  // namespace

Result<OctrTileInfo> OctrFile::tileInfo(uint32_t tile) const {
    if (tile >= m_impl->header.tileCount)
        return invalidArgument(m_impl->name + ": tile " + std::to_string(tile) + " does not exist");
    if (tile == 0) return m_impl->top->info;
    auto t = m_impl->decode(tile);
    if (!t) return t.status().withContext(m_impl->name);
    return (*t)->info;
}

Status OctrFile::verifyAllTiles() const {
    const Impl& f = *m_impl;
    const size_t count = f.header.tileCount;
    std::vector<Status> status(count);
    std::vector<OctrTileInfo> info(count);
    info[0] = f.top->info;
    tbb::parallel_for(size_t(1), count, [&](size_t t) {
        auto decoded = f.decode(uint32_t(t));
        if (decoded)
            info[t] = (*decoded)->info;
        else
            status[t] = decoded.status();
    });
    uint64_t nodes = 0, leaves = 0, held = 0;
    for (size_t t = 0; t < count; ++t) {
        OCTEX_RETURN_IF_ERROR(status[t].withContext(f.name));
        nodes += info[t].nodes;
        leaves += info[t].leaves;
        held += info[t].held;
    }
    return checkTotals(f.header, nodes, leaves, held).withContext(f.name);
}

Result<Octree> OctrFile::toOctree(const OctreeLimits& limits) const {
    const Impl& f = *m_impl;
    OctreeAssembler assembler(f.header.layout, f.header.root, f.header.maxDepth, limits);
    Rebuild rebuild{f, assembler};
    const OctrTileInfo& top = f.top->info;
    if (int(top.nodesPerLevel.size()) == f.header.tileDepth) {
        uint32_t start = 0;
        for (size_t l = 0; l + 1 < top.nodesPerLevel.size(); ++l) start += top.nodesPerLevel[l];
        rebuild.linkLevelStart = start;
    }
    rebuild.nodes = top.nodes;
    rebuild.leaves = top.leaves;
    rebuild.held = top.held;
    OCTEX_RETURN_IF_ERROR(rebuild.node(f.top->block, 0).withContext(f.name));
    OCTEX_RETURN_IF_ERROR(checkTotals(f.header, rebuild.nodes, rebuild.leaves, rebuild.held).withContext(f.name));
    auto tree = std::move(assembler).finish();
    if (!tree) return tree.status().withContext(f.name);
    return tree;
}

}  // namespace octex
