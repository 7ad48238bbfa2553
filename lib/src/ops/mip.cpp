// computeMipValues, nodeAverages: surface-weighted averages of each node's children, bottom-up;
// orNormalFlagsUp: the normal flags ORed up the tree.
#include "octex/mip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace octex {

namespace {

// Calls store(node, encoded average) for every node, children before parents.
// With keepMipValues, a node that has a mip value stands for it in its
// parent's average and is not stored.
template <typename Store>
void averageBottomUp(const Octree& tree, bool keepMipValues, Store&& store) {
    const size_t nodes = tree.nodeCount();
    const ChannelLayout& layout = tree.layout();
    const int channels = layout.channels;

    // Interior children have larger numbers than their parent (each node's
    // children are allocated when it is added), so one pass down the numbers
    // sees every child before its parent.
    std::vector<int> depth(nodes, 0);
    for (Octree::NodeIndex n = 0; n < nodes; ++n) {
        const uint8_t interior = tree.interiorMask(n);
        for (int c = 0; c < 8; ++c)
            if (interior >> c & 1u) depth[tree.childNode(n, c)] = depth[n] + 1;
    }

    std::vector<double> weight(nodes, 0.0);
    std::vector<std::array<double, 4>> average(nodes);
    std::vector<uint8_t> encoded(tree.bytesPerValue());
    for (size_t m = nodes; m-- > 0;) {
        const auto n = Octree::NodeIndex(m);
        std::array<double, 4> sum{};
        double total = 0.0;
        float decoded[4];
        const uint8_t mask = tree.childMask(n), leaves = tree.leafMask(n);
        for (int c = 0; c < 8; ++c) {
            if (!(mask >> c & 1u)) continue;
            double w;
            if (leaves >> c & 1u) {
                w = std::ldexp(1.0, 2 * (tree.maxDepth() - depth[n] - 1));
                decodeValue(layout, tree.leafValue(n, c), decoded);
                for (int ch = 0; ch < channels; ++ch) sum[ch] += w * double(decoded[ch]);
            } else {
                const Octree::NodeIndex child = tree.childNode(n, c);
                w = weight[child];
                for (int ch = 0; ch < channels; ++ch) sum[ch] += w * average[child][ch];
            }
            total += w;
        }
        weight[n] = total;
        if (const uint8_t* kept = keepMipValues ? tree.mipValue(n) : nullptr) {
            decodeValue(layout, kept, decoded);
            for (int ch = 0; ch < channels; ++ch) average[n][ch] = decoded[ch];
            continue;
        }
        for (int ch = 0; ch < channels; ++ch) average[n][ch] = total > 0.0 ? sum[ch] / total : 0.0;
        for (int ch = 0; ch < channels; ++ch) decoded[ch] = float(average[n][ch]);
        encodeValue(layout, decoded, encoded.data());
        store(n, encoded.data());
    }
}

}  // namespace

size_t computeMipValues(Octree& tree) {
    size_t computed = 0;
    averageBottomUp(tree, true, [&](Octree::NodeIndex n, const uint8_t* value) {
        tree.setMipValue(n, value);
        ++computed;
    });
    return computed;
}

std::vector<uint8_t> nodeAverages(const Octree& tree) {
    const size_t bytes = tree.bytesPerValue();
    std::vector<uint8_t> out(tree.nodeCount() * bytes);
    averageBottomUp(tree, false, [&](Octree::NodeIndex n, const uint8_t* value) {
        std::copy(value, value + bytes, out.begin() + ptrdiff_t(n * bytes));
    });
    return out;
}

size_t orNormalFlagsUp(Octree& tree) {
    // Children have larger numbers than their parent (averageBottomUp), so
    // one pass down the numbers sets every child before its parent.
    size_t changed = 0;
    for (size_t m = tree.nodeCount(); m-- > 0;) {
        const auto n = Octree::NodeIndex(m);
        uint8_t flags = tree.leafMask(n) ? tree.normalFlags(n) : uint8_t(0);
        const uint8_t interior = tree.interiorMask(n);
        for (int c = 0; c < 8; ++c)
            if (interior >> c & 1u) flags |= tree.normalFlags(tree.childNode(n, c));
        if (flags == tree.normalFlags(n)) continue;
        tree.setNormalFlags(n, flags);
        ++changed;
    }
    return changed;
}

}  // namespace octex
