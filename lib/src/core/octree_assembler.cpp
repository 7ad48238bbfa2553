// OctreeAssembler: grows a tree from depth-first node records, checking each one.
#include <cstring>
#include <limits>

#include "octex/octree.h"

namespace octex {

namespace {
std::string hexMask(uint8_t m) {
    static const char* digits = "0123456789abcdef";
    return std::string("0x") + digits[m >> 4] + digits[m & 15];
}
}  // namespace

OctreeAssembler::OctreeAssembler(const ChannelLayout& layout, const RootCube& root, int maxDepth,
                                 const OctreeLimits& limits)
    : m_tree(layout, root, maxDepth), m_limits(limits) {}

int OctreeAssembler::nextDepth() const { return m_pending.empty() ? 0 : m_pending.back().depth; }

Status OctreeAssembler::addNode(uint8_t childMask, uint8_t leafMask, uint8_t normalFlags, const uint8_t* held,
                                const uint8_t* mip, const uint8_t* leafValues) {
    if (complete()) return invalidData("node record after the end of the tree");
    const int depth = nextDepth();
    if (leafMask & ~childMask)
        return invalidData("leaf mask " + hexMask(leafMask) + " outside child mask " + hexMask(childMask) +
                           " at depth " + std::to_string(depth));
    if (normalFlags & ~kNormalAll) return invalidData("normal flags " + hexMask(normalFlags) + " use undefined bits");
    if (childMask == 0 && depth > 0) return invalidData("node with no children at depth " + std::to_string(depth));
    if (childMask != 0 && depth >= m_tree.m_maxDepth)
        return invalidData("children below the maximum depth " + std::to_string(m_tree.m_maxDepth));

    Octree& t = m_tree;
    const size_t bpv = t.m_bytesPerValue;
    const uint32_t interior = uint32_t(__builtin_popcount(unsigned(childMask & ~leafMask)));
    const uint32_t leaves = uint32_t(__builtin_popcount(leafMask));
    const size_t nodes = t.m_nodes.size();
    const bool heldStorage = !t.m_heldValues.empty() || held;
    const bool mipStorage = !t.m_mipValues.empty() || mip;
    const size_t nodeBytes =
        sizeof(NodeHeader) + 2 * sizeof(uint32_t) + (heldStorage ? bpv : 0) + (mipStorage ? bpv : 0);
    const size_t grownBytes = (heldStorage && t.m_heldValues.empty() ? nodes * bpv : 0) +
                              (mipStorage && t.m_mipValues.empty() ? nodes * bpv : 0) + interior * nodeBytes +
                              leaves * bpv;
    if (t.memoryBytes() + grownBytes > m_limits.maxMemoryBytes)
        return limitExceeded("tree exceeds the memory limit of " + std::to_string(m_limits.maxMemoryBytes) + " bytes");
    if (nodes + interior > std::numeric_limits<uint32_t>::max() ||
        t.leafCount() + leaves > std::numeric_limits<uint32_t>::max())
        return limitExceeded("tree exceeds 2^32 nodes or leaves");

    const uint32_t slot = m_started ? m_pending.back().next++ : Octree::kRoot;
    m_started = true;

    if (heldStorage && t.m_heldValues.empty()) t.m_heldValues.resize(nodes * bpv);
    if (mipStorage && t.m_mipValues.empty()) t.m_mipValues.resize(nodes * bpv);

    NodeHeader& h = t.m_nodes[slot];
    h.childMask = childMask;
    h.leafMask = leafMask;
    h.flags = uint8_t(normalFlags | (held ? Octree::kHeldBit : 0) | (mip ? Octree::kMipBit : 0));
    if (held) std::memcpy(&t.m_heldValues[slot * bpv], held, bpv);
    if (mip) std::memcpy(&t.m_mipValues[slot * bpv], mip, bpv);

    t.m_firstLeaf[slot] = uint32_t(t.leafCount());
    if (leaves) t.m_leafValues.insert(t.m_leafValues.end(), leafValues, leafValues + leaves * bpv);

    t.m_firstChild[slot] = uint32_t(nodes);
    if (interior) {
        t.m_nodes.resize(nodes + interior);
        t.m_firstChild.resize(nodes + interior, 0);
        t.m_firstLeaf.resize(nodes + interior, 0);
        if (heldStorage) t.m_heldValues.resize((nodes + interior) * bpv);
        if (mipStorage) t.m_mipValues.resize((nodes + interior) * bpv);
        m_pending.push_back({uint32_t(nodes), uint32_t(nodes + interior), depth + 1});
    }
    // A level whose slots are all filled is closed once its last subtree is.
    while (!m_pending.empty() && m_pending.back().next == m_pending.back().end) m_pending.pop_back();
    return Status::ok();
}

Result<Octree> OctreeAssembler::finish() && {
    if (!complete())
        return invalidData("tree incomplete: " + std::to_string(m_pending.size()) + " levels still expect nodes");
    return std::move(m_tree);
}

}  // namespace octex
