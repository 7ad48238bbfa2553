// What look-ups read and how many are run at once: OctreeAccess, sampleBatch, toStoredSpace.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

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
}  // namespace

OctreeAccess::OctreeAccess(const Octree& tree)
    : m_info{tree.layout(), tree.root(), tree.maxDepth(), tree.nodeBlock().heldValues != nullptr},
      m_block(tree.nodeBlock()) {}

std::unique_ptr<NodeSession> OctreeAccess::newSession() const {
    return std::make_unique<OctreeSession>(m_block);
}

Status sampleBatch(const TextureAccess& texture, const double* xyz, size_t count, Filter filter,
                   float* out, const BatchOptions& options) {
    const size_t perTask = std::max<size_t>(options.pointsPerTask, 1);
    const size_t tasks = (count + perTask - 1) / perTask;
    const size_t channels = texture.info().layout.channels;
    std::vector<Status> failures(tasks);
    tbb::parallel_for(size_t(0), tasks, [&](size_t task) {
        Sampler sampler(texture);
        const size_t end = std::min(count, (task + 1) * perTask);
        for (size_t n = task * perTask; n < end; ++n) {
            Status s = sampler.sample({xyz[3 * n], xyz[3 * n + 1], xyz[3 * n + 2]}, filter,
                                      out + n * channels);
            if (!s) {
                failures[task] = s.withContext("point " + std::to_string(n));
                return;
            }
        }
    });
    // The first failure in point order, whatever order the tasks ran in.
    for (Status& s : failures)
        if (!s) return s;
    return Status::ok();
}

void toStoredSpace(const ChannelLayout& layout, float* values) {
    for (int c = 0; c < layout.channels; ++c)
        if (layout.isSrgbChannel(c) && !std::isnan(values[c])) values[c] = linearToSrgb(values[c]);
}

}  // namespace octex
