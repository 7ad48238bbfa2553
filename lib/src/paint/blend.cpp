// blendPaint: the boundary layer, refinement both ways, the merge (blend.h).
#include "octex/blend.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "octex/cull.h"
#include "octex/mip.h"
#include "octex/tree_edit.h"

namespace octex {

namespace {

constexpr const char* kModeNames[] = {"over", "multiply", "add", "replace", "erase"};

using Kind = Octree::Location::Kind;

// The paint's straight colour and alpha (times the opacity) at a leaf.
struct PaintValue {
    std::array<float, 3> colour{};
    float alpha = 0.0f;
};

PaintValue straightPaint(const std::array<float, 4>& premultiplied, float opacity) {
    PaintValue p;
    const float a = std::clamp(premultiplied[3], 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) p.colour[size_t(c)] = a > 0.0f ? premultiplied[size_t(c)] / a : 0.0f;
    p.alpha = a * opacity;
    return p;
}

PaintValue paintValue(const uint8_t* stored, float opacity) {
    std::array<float, 4> v{};
    decodeValue(paintLayout(), stored, v.data());
    return straightPaint(v, opacity);
}

// A leaf of a tree: its index and cell.
struct LeafRef {
    uint32_t index = 0;
    CellCoord cell;
};

// Every leaf of `tree` in depth-first order (collectLeaves()'s).
std::vector<LeafRef> leafRefs(const Octree& tree) {
    struct Collector {
        const Octree& tree;
        std::vector<LeafRef> out;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex n, int c, const CellCoord& cell, const uint8_t*) {
            out.push_back({tree.leafIndex(n, c), cell});
        }
    };
    Collector collector{tree, {}};
    collector.out.reserve(tree.leafCount());
    tree.visitDepthFirst(collector);
    return std::move(collector.out);
}

// The premultiplied paint at each of `leaves` (in their order): the value of
// the paint leaf at its cell or above it, 0 where the paint has none.
std::vector<std::array<float, 4>> paintAtLeaves(const Octree& paint, const std::vector<LeafRef>& leaves) {
    std::vector<std::array<float, 4>> out(leaves.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const Octree::Location at = paint.locate(leaves[i].cell);
            if (at.kind == Octree::Location::Kind::Leaf)
                decodeValue(paintLayout(), paint.leafValue(at.node, at.child), out[i].data());
        }
    });
    return out;
}

// Blends paint into values of one texture layout (the table in blend.h).
class Blender {
public:
    Blender(const ChannelLayout& layout, BlendMode mode)
        : m_layout(layout), m_mode(mode), m_colours(layout.channels - (layout.hasAlpha ? 1 : 0)) {}

    bool hasColour() const { return m_colours > 0; }

    // The texture leaf `under` blended with `paint` into `out`; false when the leaf goes.
    bool blend(const uint8_t* under, const PaintValue& paint, uint8_t* out) const {
        float x[4];
        decodeValue(m_layout, under, x);
        const float a = paint.alpha;
        float& alpha = x[m_layout.channels - 1];
        for (int c = 0; c < m_colours; ++c) {
            const float p = paintChannel(paint, c);
            switch (m_mode) {
                case BlendMode::Over: x[c] = a * p + (1.0f - a) * x[c]; break;
                case BlendMode::Multiply: x[c] = x[c] * (1.0f - a + a * p); break;
                case BlendMode::Add: x[c] = x[c] + a * p; break;
                case BlendMode::Replace:
                    if (a > 0.0f) x[c] = p;
                    break;
                case BlendMode::Erase: break;
            }
        }
        if (m_layout.hasAlpha) {
            if (m_mode == BlendMode::Over) alpha = a + (1.0f - a) * alpha;
            if (m_mode == BlendMode::Replace && a > 0.0f) alpha = a;
            if (m_mode == BlendMode::Erase) alpha = (1.0f - a) * alpha;
        } else if (m_mode == BlendMode::Erase && a >= kNewLeafAlpha) {
            return false;
        }
        encodeValue(m_layout, x, out);
        return true;
    }

    // A new leaf of paint where the texture has none; false where it makes none.
    bool create(const PaintValue& paint, uint8_t* out) const {
        const bool makes = m_mode == BlendMode::Over || m_mode == BlendMode::Add || m_mode == BlendMode::Replace;
        if (!makes || !(paint.alpha > 0.0f) || (!m_layout.hasAlpha && paint.alpha < kNewLeafAlpha)) return false;
        float x[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        for (int c = 0; c < m_colours; ++c) x[c] = paintChannel(paint, c);
        if (m_layout.hasAlpha) x[m_layout.channels - 1] = paint.alpha;
        encodeValue(m_layout, x, out);
        return true;
    }

private:
    float paintChannel(const PaintValue& paint, int c) const {
        if (m_colours == 1) return 0.2126f * paint.colour[0] + 0.7152f * paint.colour[1] + 0.0722f * paint.colour[2];
        return paint.colour[size_t(std::min(c, 2))];
    }

    const ChannelLayout& m_layout;
    BlendMode m_mode;
    int m_colours;
};

// The leaves the paint makes where `texture` has no cell, in the paint's leaf order.
std::vector<LeafSample> newLeaves(const Octree& texture, const Octree& paint, const Blender& blender, float opacity) {
    const std::vector<LeafSample> candidates = collectLeaves(paint);
    std::vector<uint8_t> makes(candidates.size(), 0);
    std::vector<LeafSample> made(candidates.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, candidates.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (texture.locate(candidates[i].cell).kind != Octree::Location::Kind::Empty) continue;
            made[i] = candidates[i];
            made[i].value = {};
            makes[i] = blender.create(paintValue(candidates[i].value.data(), opacity), made[i].value.data());
        }
    });
    std::vector<LeafSample> out;
    for (size_t i = 0; i < candidates.size(); ++i)
        if (makes[i]) out.push_back(made[i]);
    return out;
}

// Which of `leaves` (the refined texture's) stand for the surface: all of them
// when it was culled to the surface; otherwise the input's own leaves and
// those under paint (a refined child without paint may lie off the surface).
std::vector<uint8_t> surfaceLeaves(const Octree& tree, const std::vector<LeafRef>& leaves,
                                   const std::vector<std::array<float, 4>>& leafPaint, const LeafPredicate& made,
                                   bool culled) {
    std::vector<uint8_t> out(leaves.size(), 1);
    if (culled) return out;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i)
            out[i] = leafPaint[i][3] > 0.0f || !made(leaves[i].cell, tree.leafValue(leaves[i].index)) ? 1 : 0;
    });
    return out;
}

// For every node of `texture` with a held value, by node number, the
// paint over the surface below it: the average of `leafPaint` (the paint at
// each leaf, in depth-first leaf order) over the leaves `counted` marks, each
// by its volume.
std::vector<std::pair<Octree::NodeIndex, std::array<float, 4>>>
paintUnderHeldValues(const Octree& texture, const std::vector<std::array<float, 4>>& leafPaint,
                     const std::vector<uint8_t>& counted) {
    struct Sum {
        std::array<double, 4> paint{};
        double volume = 0.0;
    };
    std::vector<std::pair<Octree::NodeIndex, std::array<float, 4>>> out;
    size_t next = 0;  // the next leaf, in depth-first order
    const auto visit = [&](auto&& self, Octree::NodeIndex n, const CellCoord& cell) -> Sum {
        Sum sum;
        for (int c = 0; c < 8; ++c) {
            if (!(texture.childMask(n) >> c & 1u)) continue;
            Sum child;
            if (texture.leafMask(n) >> c & 1u) {
                child.volume = counted[next] ? std::ldexp(1.0, -3 * (cell.depth + 1)) : 0.0;
                for (int k = 0; k < 4; ++k) child.paint[size_t(k)] = double(leafPaint[next][size_t(k)]) * child.volume;
                ++next;
            } else {
                child = self(self, texture.childNode(n, c), cell.child(c));
            }
            for (int k = 0; k < 4; ++k) sum.paint[size_t(k)] += child.paint[size_t(k)];
            sum.volume += child.volume;
        }
        if (texture.hasHeldValue(n) && sum.volume > 0.0) {
            std::array<float, 4> average{};
            for (int k = 0; k < 4; ++k) average[size_t(k)] = float(sum.paint[size_t(k)] / sum.volume);
            out.emplace_back(n, average);
        }
        return sum;
    };
    visit(visit, Octree::kRoot, CellCoord{});
    return out;
}

// The depth of the shallowest leaf (kMaxDepth + 1 when there is none).
int shallowestLeaf(const OctreeStats& stats) {
    for (int d = 0; d <= kMaxDepth; ++d)
        if (stats.leavesPerDepth[size_t(d)] > 0) return d;
    return kMaxDepth + 1;
}

// Whether `cell` is empty in `paint` (paint.locate(cell).kind == Empty), for a
// cell of the depth of `leaf`, a leaf of `paint` whose ancestors at depths
// 0..leaf.depth - 1 are the nodes path[0..]: locate()'s descent, started at the
// deepest ancestor the two cells share instead of the root.
bool emptyBeside(const Octree& paint, const std::array<Octree::NodeIndex, kMaxDepth + 1>& path, const CellCoord& leaf,
                 const CellCoord& cell) {
    const uint32_t differ = (leaf.i ^ cell.i) | (leaf.j ^ cell.j) | (leaf.k ^ cell.k);  // not 0: another cell
    const int shared = cell.depth - (32 - __builtin_clz(differ));  // the same ancestors down to this depth
    Octree::NodeIndex n = path[size_t(shared)];
    for (int d = shared; d < cell.depth; ++d) {
        const int c = cell.ancestor(d + 1).childIndex();
        if (!(paint.childMask(n) >> c & 1u)) return true;
        if (paint.leafMask(n) >> c & 1u) return false;
        n = paint.childNode(n, c);
    }
    return false;  // an interior node
}

// Step 1: transparent leaves in the empty cells beside the paint's leaves, at
// their depth. Where candidates nest, the finer ones stay. The leaves are
// visited in parallel, each thread keeping the empty neighbours it finds (a
// small cache of recent ones skips most repeats); sorted and made unique, they
// are the same keys in the same order whatever the threads did.
std::vector<LeafSample> boundaryLayer(const Octree& paint, const std::vector<LeafSample>& leaves) {
    tbb::enumerable_thread_specific<std::vector<uint64_t>> found;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<uint64_t>& out = found.local();
        std::vector<uint64_t> recent(1024, 0);  // direct-mapped by key; 0 is no cell key
        for (size_t l = r.begin(); l != r.end(); ++l) {
            const CellCoord& c = leaves[l].cell;
            std::array<Octree::NodeIndex, kMaxDepth + 1> path{};
            path[0] = Octree::kRoot;
            for (int d = 0; d + 1 < c.depth; ++d)
                path[size_t(d + 1)] = paint.childNode(path[size_t(d)], c.ancestor(d + 1).childIndex());
            const int64_t side = int64_t(1) << c.depth;
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int64_t i = int64_t(c.i) + dx, j = int64_t(c.j) + dy, k = int64_t(c.k) + dz;
                        if ((dx == 0 && dy == 0 && dz == 0) || i < 0 || j < 0 || k < 0 || i >= side || j >= side ||
                            k >= side)
                            continue;
                        const CellCoord n{c.depth, uint32_t(i), uint32_t(j), uint32_t(k)};
                        const uint64_t key = cellKey(n);
                        uint64_t& slot = recent[size_t((key * 0x9E3779B97F4A7C15ull) >> 54)];
                        if (slot == key) continue;
                        if (!emptyBeside(paint, path, c, n)) continue;
                        slot = key;
                        out.push_back(key);
                    }
        }
    });
    std::vector<uint64_t> keys;
    for (const std::vector<uint64_t>& part : found) keys.insert(keys.end(), part.begin(), part.end());
    std::sort(keys.begin(), keys.end());  // a deterministic order
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    // A candidate with a finer candidate inside it goes. The keys of a cell's
    // descendants s levels down are [key << 3s, (key + 1) << 3s), and sorted
    // keys go by depth, then Morton order: a binary search per deeper depth.
    const auto depthOf = [](uint64_t key) { return (63 - __builtin_clzll(key)) / 3; };
    const int deepest = keys.empty() ? 0 : depthOf(keys.back());
    std::vector<LeafSample> out;
    out.reserve(keys.size());
    for (const uint64_t key : keys) {
        bool finer = false;
        for (int s = 1; !finer && depthOf(key) + s <= deepest; ++s) {
            const auto below = std::lower_bound(keys.begin(), keys.end(), key << (3 * s));
            finer = below != keys.end() && *below < (key + 1) << (3 * s);
        }
        if (finer) continue;
        LeafSample s;
        s.cell = cellFromKey(key);
        out.push_back(s);
    }
    return out;
}

}  // namespace

const char* toString(BlendMode mode) { return kModeNames[size_t(mode)]; }

Result<BlendMode> parseBlendMode(const std::string& name) {
    for (size_t m = 0; m < std::size(kModeNames); ++m)
        if (name == kModeNames[m]) return BlendMode(m);
    return invalidArgument("blend mode '" + name + "' is not one of over, multiply, add, replace, erase");
}

ChannelLayout paintLayout() {
    ChannelLayout layout;
    layout.channels = 4;
    layout.type = SampleType::F32;
    layout.space = ColorSpace::Linear;
    layout.role = Role::Other;
    layout.hasAlpha = true;
    return layout;
}

Result<Octree> blendPaint(const Octree& texture, const Octree& paint, const BlendOptions& options,
                          BlendReport* report) {
    if (paint.layout() != paintLayout()) return invalidArgument("blend: the paint is not in the paint layout");
    if (paint.root() != texture.root())
        return invalidArgument("blend: the paint and the texture have different root cubes");
    if (!(options.opacity >= 0.0 && options.opacity <= 1.0))
        return invalidArgument("blend: opacity " + std::to_string(options.opacity) + " is not in [0, 1]");
    const Blender blender(texture.layout(), options.mode);
    if (!blender.hasColour()) return invalidArgument("blend: the texture has no colour channel");
    const float opacity = float(options.opacity);
    const OctreeLimits& limits = options.limits;
    const int maxDepth = std::max(texture.maxDepth(), paint.maxDepth());
    BlendReport rep;
    rep.leavesBefore = texture.leafCount();
    rep.paintLeaves = paint.leafCount();

    // Steps 1 and 2 (the boundary layer, in a copy of the paint only step 2
    // reads; the texture refined where paint or boundary is finer), skipped
    // where no paint leaf is deeper than the texture's shallowest leaf.
    const OctreeStats textureStats = texture.stats(), paintStats = paint.stats();
    OCTEX_ASSIGN_OR_RETURN(const Octree deepPaint, withMaxDepth(paint, maxDepth, limits));
    OCTEX_ASSIGN_OR_RETURN(Octree refinedTexture, withMaxDepth(texture, maxDepth, limits));
    if (paintStats.deepestLeaf > shallowestLeaf(textureStats)) {
        std::vector<LeafSample> boundedLeaves = collectLeaves(deepPaint);
        const std::vector<LeafSample> boundary = boundaryLayer(deepPaint, boundedLeaves);
        rep.boundaryCells = boundary.size();
        boundedLeaves.insert(boundedLeaves.end(), boundary.begin(), boundary.end());
        OCTEX_ASSIGN_OR_RETURN(const Octree bounded, rebuildOctree(paint.layout(), paint.root(), maxDepth,
                                                                   std::move(boundedLeaves), NodeValues{}, limits));
        OCTEX_ASSIGN_OR_RETURN(refinedTexture,
                               refineWhereFiner(std::move(refinedTexture), bounded, {}, limits, &rep.textureRefined));
    }
    // The leaves the merge makes (the input's own stay), culled to the surface when it is given.
    const LeafPredicate made = [&](const CellCoord& cell, const uint8_t*) {
        const Octree::Location at = texture.locate(cell);
        return !(at.kind == Kind::Leaf && at.cell == cell);
    };
    CullOptions cull;
    cull.limits = limits;
    cull.candidates = made;
    if (options.surface != nullptr && rep.textureRefined > 0) {
        CullReport culled;
        OCTEX_ASSIGN_OR_RETURN(refinedTexture, cullToSurface(refinedTexture, *options.surface, cull, &culled));
        rep.culled += culled.leavesBefore - culled.leavesAfter;
    }
    // Step 3: the paint refined where the texture is finer. Not its boundary:
    // that would read as transparent paint off the surface too, where the
    // look-up finds no cell.
    Octree refinedPaint = deepPaint;
    const int textureDeepest = std::max(textureStats.deepestLeaf, rep.textureRefined > 0 ? paintStats.deepestLeaf : -1);
    if (textureDeepest > shallowestLeaf(paintStats)) {
        OCTEX_ASSIGN_OR_RETURN(refinedPaint, refineWhereFiner(std::move(refinedPaint), refinedTexture, {}, limits,
                                                              &rep.paintRefined));
    }

    // Step 4: the merge, each leaf blended once: in place, unless leaves go or come.
    Octree merged = std::move(refinedTexture);
    const std::vector<LeafRef> refs = leafRefs(merged);
    const std::vector<std::array<float, 4>> leafPaint = paintAtLeaves(refinedPaint, refs);
    enum : uint8_t { kKept, kBlended, kRemoved };
    std::vector<uint8_t> fate(refs.size(), kKept);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, refs.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const PaintValue p = straightPaint(leafPaint[i], opacity);
            if (!(p.alpha > 0.0f)) continue;
            StoredValue out{};
            const bool kept = blender.blend(merged.leafValue(refs[i].index), p, out.data());
            if (kept) merged.setLeafValue(refs[i].index, out.data());
            fate[i] = kept ? kBlended : kRemoved;
        }
    });
    std::unordered_set<uint64_t> changed;  // nodes above a changed leaf
    const auto markChanged = [&](const CellCoord& cell) {
        for (uint64_t key = cellKey(cell) >> 3; changed.insert(key).second && key > 1;) key >>= 3;
    };
    for (size_t i = 0; i < refs.size(); ++i) {
        if (fate[i] == kKept) continue;
        ++(fate[i] == kBlended ? rep.blended : rep.removed);
        markChanged(refs[i].cell);
    }
    // Held values: each node's colour at its level, blended with the paint over the surface below it.
    const std::vector<uint8_t> counted = surfaceLeaves(merged, refs, leafPaint, made, options.surface != nullptr);
    for (const auto& [node, average] : paintUnderHeldValues(merged, leafPaint, counted)) {
        const PaintValue p = straightPaint(average, opacity);
        if (!(p.alpha > 0.0f)) continue;
        StoredValue out{};
        if (blender.blend(merged.heldValue(node), p, out.data())) {
            merged.setHeldValue(node, out.data());
            ++rep.heldBlended;
        }
    }
    // New leaves: paint where the texture has no cell.
    const std::vector<LeafSample> fresh = newLeaves(merged, refinedPaint, blender, opacity);
    rep.added = fresh.size();
    for (const LeafSample& s : fresh) markChanged(s.cell);

    const bool hadMip = texture.stats().mipValues > 0;
    if (rep.removed > 0 || rep.added > 0) {
        std::vector<LeafSample> leaves = collectLeaves(merged);  // the order of refs
        size_t kept = 0;
        for (size_t i = 0; i < leaves.size(); ++i)
            if (fate[i] != kRemoved) leaves[kept++] = leaves[i];
        leaves.resize(kept);
        leaves.insert(leaves.end(), fresh.begin(), fresh.end());
        NodeValues carried = collectNodeValues(merged);
        for (const uint64_t key : changed) carried.mip.erase(key);
        OCTEX_ASSIGN_OR_RETURN(merged, rebuildOctree(texture.layout(), texture.root(), maxDepth, std::move(leaves),
                                                     carried, limits));
        if (options.surface != nullptr && rep.added > 0) {
            CullReport culled;
            OCTEX_ASSIGN_OR_RETURN(merged, cullToSurface(merged, *options.surface, cull, &culled));
            rep.culled += culled.leavesBefore - culled.leavesAfter;
        }
    }
    if (hadMip) {
        rep.mipValuesRecomputed = recomputeMipValues(merged, changed);
        rep.mipValuesRecomputed += computeMipValues(merged);  // nodes refinement made
    }
    rep.leavesAfter = merged.leafCount();
    if (report != nullptr) *report = rep;
    return merged;
}

Result<Octree> textureAsPaint(const Octree& layer, const OctreeLimits& limits) {
    const ChannelLayout& from = layer.layout();
    const ChannelLayout to = paintLayout();
    const int colours = from.channels - (from.hasAlpha ? 1 : 0);
    const auto convert = [&](const uint8_t* stored, uint8_t* out) {
        float v[4];
        decodeValue(from, stored, v);
        const float alpha = from.hasAlpha ? std::clamp(v[from.channels - 1], 0.0f, 1.0f) : 1.0f;
        float p[4];
        for (int c = 0; c < 3; ++c) p[c] = alpha * (colours >= 3 ? v[c] : colours == 1 ? v[0] : c < 2 ? v[c] : 0.0f);
        p[3] = alpha;
        encodeValue(to, p, out);
    };
    std::vector<LeafSample> leaves = collectLeaves(layer);
    for (LeafSample& s : leaves) {
        std::array<uint8_t, 16> out{};
        convert(s.value.data(), out.data());
        s.value = out;
    }
    NodeValues values = collectNodeValues(layer);
    values.mip.clear();
    for (auto& [key, held] : values.held) {
        StoredValue out{};
        convert(held.data(), out.data());
        held = out;
    }
    return rebuildOctree(to, layer.root(), layer.maxDepth(), std::move(leaves), values, limits);
}

}  // namespace octex
