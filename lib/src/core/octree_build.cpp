// buildOctree: the tree holding a set of leaf samples, emitted depth-first into an assembler.
#include <tbb/parallel_sort.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "octex/octree.h"

namespace octex {

namespace {

std::string describe(const CellCoord& c) {
    return "(" + std::to_string(c.depth) + ", " + std::to_string(c.i) + ", " + std::to_string(c.j) + ", " +
           std::to_string(c.k) + ")";
}

// A sample's position in depth-first order: its Morton code aligned to maxDepth, then its depth.
struct SortKey {
    uint64_t aligned;
    uint32_t depth;
    uint32_t index;
    bool operator<(const SortKey& o) const { return aligned != o.aligned ? aligned < o.aligned : depth < o.depth; }
};

class Emitter {
public:
    Emitter(OctreeAssembler& out, const std::vector<LeafSample>& samples, const std::vector<SortKey>& order, size_t bpv)
        : m_out(out), m_samples(samples), m_order(order), m_bpv(bpv) {}

    // Emits the node at `cell` holding the sorted samples [begin, end), then its interior children.
    Status emit(const CellCoord& cell, size_t begin, size_t end) {
        size_t groupBegin[9];
        uint8_t childMask = 0, leafMask = 0, flags = 0;
        uint8_t leafValues[8 * 16];
        size_t leaves = 0;
        size_t i = begin;
        for (int c = 0; c < 8; ++c) {
            groupBegin[c] = i;
            while (i < end && childOf(i, cell.depth) == c) flags |= sample(i++).normalFlags;
            if (i == groupBegin[c]) continue;
            childMask |= uint8_t(1u << c);
            const LeafSample& first = sample(groupBegin[c]);
            if (first.cell.depth == cell.depth + 1) {
                // Sorted depth-first, a leaf comes right before any cell inside it.
                if (i - groupBegin[c] > 1)
                    return invalidArgument("cell " + describe(sample(groupBegin[c] + 1).cell) + " lies inside leaf " +
                                           describe(first.cell));
                leafMask |= uint8_t(1u << c);
                std::memcpy(leafValues + leaves++ * m_bpv, first.value.data(), m_bpv);
            }
        }
        groupBegin[8] = i;
        OCTEX_RETURN_IF_ERROR(m_out.addNode(childMask, leafMask, flags, nullptr, nullptr, leafValues));
        for (int c = 0; c < 8; ++c) {
            if ((childMask & ~leafMask) >> c & 1u)
                OCTEX_RETURN_IF_ERROR(emit(cell.child(c), groupBegin[c], groupBegin[c + 1]));
        }
        return Status::ok();
    }

private:
    const LeafSample& sample(size_t sorted) const { return m_samples[m_order[sorted].index]; }
    int childOf(size_t sorted, int depth) const { return sample(sorted).cell.ancestor(depth + 1).childIndex(); }

    OctreeAssembler& m_out;
    const std::vector<LeafSample>& m_samples;
    const std::vector<SortKey>& m_order;
    size_t m_bpv;
};

}  // namespace

Result<Octree> buildOctree(const ChannelLayout& layout, const RootCube& root, int maxDepth,
                           std::vector<LeafSample> samples, const OctreeLimits& limits) {
    OCTEX_RETURN_IF_ERROR(layout.validate());
    if (maxDepth < 1 || maxDepth > kMaxDepth)
        return invalidArgument("maximum depth " + std::to_string(maxDepth) + " is not 1.." + std::to_string(kMaxDepth));
    if (!(root.edge > 0.0) || !std::isfinite(root.edge))
        return invalidArgument("root cube edge is not a positive number");
    if (samples.size() > std::numeric_limits<uint32_t>::max()) return limitExceeded("more than 2^32 samples");

    std::vector<SortKey> order(samples.size());
    for (size_t n = 0; n < samples.size(); ++n) {
        const CellCoord& c = samples[n].cell;
        const uint32_t cells = c.depth >= 0 && c.depth <= 31 ? uint32_t(1) << c.depth : 0;
        if (c.depth < 1 || c.depth > maxDepth || c.i >= cells || c.j >= cells || c.k >= cells)
            return invalidArgument("cell " + describe(c) + " is outside depths 1.." + std::to_string(maxDepth) +
                                   " or its depth's range");
        order[n] = {mortonEncode(c.i, c.j, c.k) << (3 * (maxDepth - c.depth)), uint32_t(c.depth), uint32_t(n)};
    }
    tbb::parallel_sort(order.begin(), order.end());
    for (size_t n = 1; n < order.size(); ++n) {
        if (!(order[n - 1] < order[n]))
            return invalidArgument("cell " + describe(samples[order[n].index].cell) + " given twice");
    }

    OctreeAssembler assembler(layout, root, maxDepth, limits);
    Emitter emitter(assembler, samples, order, layout.bytesPerValue());
    OCTEX_RETURN_IF_ERROR(emitter.emit(CellCoord{}, 0, order.size()));
    return std::move(assembler).finish();
}

}  // namespace octex
