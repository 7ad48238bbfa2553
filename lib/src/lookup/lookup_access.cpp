// What look-ups read and how many are run at once: OctreeAccess, sampleBatch, toStoredSpace.
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "octex/lookup.h"
#include "octex/octree.h"

namespace octex {

const char* toString(Filter f) {
    switch (f) {
        case Filter::Nearest: return "nearest";
        case Filter::Smooth: return "smooth";
        case Filter::Quartic: return "quartic";
    }
    return "unknown";
}

namespace {
class OctreeSession final : public NodeSession {
public:
    explicit OctreeSession(const NodeBlock& block) : m_block(block) {}
    const NodeBlock& top() override { return m_block; }
    Result<const NodeBlock*> linked(uint32_t link) override {
        return internalError("an in-memory octree has no link " + std::to_string(link));
    }

private:
    NodeBlock m_block;
};

// colourDepthOf() from the tree's stats.
int colourDepthFrom(const Octree& tree, const OctreeStats& stats) {
    struct Shallowest {
        const Octree& tree;
        int depth;
        void node(Octree::NodeIndex n, const CellCoord& c) {
            if (tree.hasHeldValue(n)) depth = std::min(depth, c.depth);
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    Shallowest found{tree, kMaxDepth + 1};
    for (int d = 1; d <= tree.maxDepth() && found.depth > kMaxDepth; ++d)
        if (stats.leavesPerDepth[size_t(d)] > 0) found.depth = d;
    if (stats.heldValues > 0) tree.visitDepthFirst(found);
    return found.depth > kMaxDepth ? 0 : found.depth;
}

// The depth of every leaf when they are all at one depth, else -1.
int uniformLeafDepth(const OctreeStats& stats) {
    if (stats.leaves == 0) return -1;
    return stats.leavesPerDepth[size_t(stats.deepestLeaf)] == stats.leaves ? stats.deepestLeaf : -1;
}
}  // namespace

int colourDepthOf(const Octree& tree) { return colourDepthFrom(tree, tree.stats()); }

OctreeAccess::OctreeAccess(const Octree& tree, double bleedTolerance)
    : m_info{tree.layout(), tree.root(), tree.maxDepth(), tree.nodeBlock().heldValues != nullptr},
      m_block(tree.nodeBlock()) {
    const OctreeStats stats = tree.stats();
    m_info.leafDepth = uniformLeafDepth(stats);
    m_info.colourDepth = colourDepthFrom(tree, stats);
    if (m_block.heldValues) m_block.colourDepth = m_info.colourDepth;
    if (!m_block.mipValues) return;
    const Minifiability rule = minifiableNodes(tree, bleedTolerance);
    if (rule.invalid == 0) return;
    m_nodes.assign(m_block.nodes, m_block.nodes + m_block.nodeCount);
    for (size_t n = 0; n < m_nodes.size(); ++n)
        if (!rule.valid[n]) m_nodes[n].flags &= uint8_t(~NodeHeader::kMipBit);
    m_block.nodes = m_nodes.data();
}

std::unique_ptr<NodeSession> OctreeAccess::newSession() const { return std::make_unique<OctreeSession>(m_block); }

namespace {
// Points in the order to visit them: by the Morton code of their cell at the
// texture's depth (points outside the cube last, in their given order).
std::vector<uint32_t> coherentOrder(const TextureInfo& info, const double* xyz, size_t count) {
    struct Key {
        uint64_t morton;
        uint32_t index;
        bool operator<(const Key& o) const { return morton != o.morton ? morton < o.morton : index < o.index; }
    };
    std::vector<Key> keys(count);
    const double cells = std::ldexp(1.0, info.maxDepth);
    tbb::parallel_for(size_t(0), count, [&](size_t n) {
        uint32_t ijk[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
            const double u = info.root.cellUnits(xyz[3 * n + size_t(a)], a, info.maxDepth);
            inside = inside && u >= 0.0 && u <= cells;
            ijk[a] = inside ? uint32_t(std::min(u, cells - 1.0)) : 0u;
        }
        keys[n] = {inside ? mortonEncode(ijk[0], ijk[1], ijk[2]) : ~uint64_t(0), uint32_t(n)};
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    std::vector<uint32_t> order(count);
    for (size_t n = 0; n < count; ++n) order[n] = keys[n].index;
    return order;
}
}  // namespace

Status sampleBatch(const TextureAccess& texture, const double* xyz, size_t count, Filter filter, float* out,
                   const BatchOptions& options) {
    if (count > std::numeric_limits<uint32_t>::max()) return invalidArgument("more than 2^32 points in one batch");
    const size_t perTask = std::max<size_t>(options.pointsPerTask, 1);
    const size_t tasks = (count + perTask - 1) / perTask;
    const size_t channels = texture.info().layout.channels;
    const std::vector<uint32_t> order =
        options.reorder ? coherentOrder(texture.info(), xyz, count) : std::vector<uint32_t>();
    std::vector<Status> failures(tasks);
    tbb::parallel_for(size_t(0), tasks, [&](size_t task) {
        Sampler sampler(texture);
        const size_t end = std::min(count, (task + 1) * perTask);
        for (size_t visit = task * perTask; visit < end; ++visit) {
            const size_t n = order.empty() ? visit : order[visit];
            Status s =
                sampler.sample({xyz[3 * n], xyz[3 * n + 1], xyz[3 * n + 2]}, options.width, filter, out + n * channels);
            if (!s) {  // a block that cannot be loaded: the message names it
                failures[task] = s;
                return;
            }
        }
    });
    // The first failure in visiting order, whatever order the tasks ran in.
    for (Status& s : failures)
        if (!s) return s;
    return Status::ok();
}

void toStoredSpace(const ChannelLayout& layout, float* values) {
    for (int c = 0; c < layout.channels; ++c)
        if (layout.isSrgbChannel(c) && !std::isnan(values[c])) values[c] = linearToSrgb(values[c]);
}

}  // namespace octex
