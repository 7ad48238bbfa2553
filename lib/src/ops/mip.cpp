// computeMipValues, nodeAverages: surface-weighted averages of each node's children, bottom-up;
// orNormalFlagsUp: the normal flags ORed up the tree; minifiableNodes: validity for minification.
#include "octex/mip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace octex {

namespace {

// The depth of every node. Interior children have larger numbers than their
// parent (each node's children are allocated when it is added), so one pass
// down the numbers sees every parent before its children, and one pass up
// every child before its parent.
std::vector<int> nodeDepths(const Octree& tree) {
    std::vector<int> depth(tree.nodeCount(), 0);
    for (Octree::NodeIndex n = 0; n < tree.nodeCount(); ++n) {
        const uint8_t interior = tree.interiorMask(n);
        for (int c = 0; c < 8; ++c)
            if (interior >> c & 1u) depth[tree.childNode(n, c)] = depth[n] + 1;
    }
    return depth;
}

// Calls store(node, encoded average) for every node, children before parents.
// With keepMipValues, a node that has a mip value stands for it in its
// parent's average and is not stored.
template <typename Store>
void averageBottomUp(const Octree& tree, bool keepMipValues, Store&& store) {
    const size_t nodes = tree.nodeCount();
    const ChannelLayout& layout = tree.layout();
    const int channels = layout.channels;

    const std::vector<int> depth = nodeDepths(tree);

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
    // One pass up the node numbers sets every child before its parent (nodeDepths).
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

Minifiability minifiableNodes(const Octree& tree, double bleedTolerance) {
    const size_t nodes = tree.nodeCount();
    const ChannelLayout& layout = tree.layout();
    const int channels = layout.channels;
    const double limit = (bleedTolerance > 0.0 ? bleedTolerance : 0.0) + kBleedFloatSlack;  // NaN fails the test
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    Minifiability result;
    result.valid.assign(nodes, false);
    const std::vector<int> depth = nodeDepths(tree);

    // The range of the leaf values below each node, per channel (stored
    // encoding scaled to [0,1]); a NaN channel makes the range infinite.
    constexpr float kInf = std::numeric_limits<float>::infinity();
    std::vector<std::array<float, 4>> low(nodes), high(nodes);
    float value[4];
    for (size_t m = nodes; m-- > 0;) {
        const auto n = Octree::NodeIndex(m);
        std::array<float, 4> lo, hi;
        lo.fill(kInf);
        hi.fill(-kInf);
        const uint8_t mask = tree.childMask(n), leaves = tree.leafMask(n);
        for (int c = 0; c < 8; ++c) {
            if (!(mask >> c & 1u)) continue;
            if (leaves >> c & 1u) {
                decodeStoredScaled(layout, tree.leafValue(n, c), value);
                for (int ch = 0; ch < channels; ++ch) {
                    const bool nan = std::isnan(value[ch]);
                    lo[ch] = std::min(lo[ch], nan ? -kInf : value[ch]);
                    hi[ch] = std::max(hi[ch], nan ? kInf : value[ch]);
                }
            } else {
                const Octree::NodeIndex child = tree.childNode(n, c);
                for (int ch = 0; ch < channels; ++ch) {
                    lo[ch] = std::min(lo[ch], low[child][ch]);
                    hi[ch] = std::max(hi[ch], high[child][ch]);
                }
            }
        }
        low[n] = lo;
        high[n] = hi;

        bool valid = false;
        if (const uint8_t* mip = tree.mipValue(n)) {
            valid = true;
            // An infinite tolerance switches the rule off, a NaN mip value included.
            if (hasOpposingNormals(tree.normalFlags(n)) && limit < kInfinity) {
                decodeStoredScaled(layout, mip, value);
                for (int ch = 0; ch < channels && valid; ++ch)
                    valid = double(hi[ch]) - double(value[ch]) <= limit && double(value[ch]) - double(lo[ch]) <= limit;
            }
        }
        result.valid[n] = valid;
        if (!valid) {
            ++result.invalidPerDepth[size_t(depth[n])];
            ++result.invalid;
        }
    }
    return result;
}

size_t recomputeMipValues(Octree& tree, const std::unordered_set<uint64_t>& nodeKeys) {
    if (nodeKeys.empty()) return 0;
    struct Finder {
        const Octree& tree;
        const std::unordered_set<uint64_t>& keys;
        std::vector<Octree::NodeIndex> found;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            if (keys.count(cellKey(cell))) found.push_back(n);
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    Finder finder{tree, nodeKeys, {}};
    tree.visitDepthFirst(finder);
    if (finder.found.empty()) return 0;
    const std::vector<uint8_t> averages = nodeAverages(tree);
    for (Octree::NodeIndex n : finder.found) tree.setMipValue(n, &averages[n * tree.bytesPerValue()]);
    return finder.found.size();
}

}  // namespace octex
