// mergeAdaptive: bottom-up merges checked on stored values and on look-ups at
// probe points; surfaceCentroids: the probes of a bake.
#include "octex/adaptive.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/rasterize.h"
#include "octex/tree_edit.h"

namespace octex {

namespace {

using Vec3 = std::array<double, 3>;

// Largest channel difference; infinite where exactly one of them has no colour.
double difference(int channels, const float* a, const float* b) {
    double d = 0.0;
    for (int c = 0; c < channels; ++c) {
        if (std::isnan(a[c]) || std::isnan(b[c])) {
            if (std::isnan(a[c]) != std::isnan(b[c])) return std::numeric_limits<double>::infinity();
            continue;
        }
        d = std::max(d, std::abs(double(a[c]) - double(b[c])));
    }
    return d;
}

// A node that may become a leaf.
struct Candidate {
    CellCoord cell;
    Octree::NodeIndex node = 0;  // in the tree of the level being merged
    uint8_t flags = 0;
};

class Merger {
public:
    Merger(const Octree& input, const AdaptiveOptions& options, const OctreeLimits& limits)
        : m_input(input),
          m_layout(input.layout()),
          m_channels(input.layout().channels),
          m_bytes(input.bytesPerValue()),
          m_limit(options.tolerance + kAdaptiveFloatSlack),
          m_limits(limits),
          m_averages(nodeAverages(input)) {}

    Result<Octree> run(const std::vector<Vec3>& probes, AdaptiveReport& report);

private:
    // The input's average of the node at `cell` (a node of the input: every
    // node of a merged tree is one).
    const uint8_t* average(const CellCoord& cell) const {
        return &m_averages[size_t(m_input.locate(cell).node) * m_bytes];
    }
    // The same for node n of the tree being merged.
    const uint8_t* averageOfNode(Octree::NodeIndex n) const { return &m_levelAverages[size_t(n) * m_bytes]; }
    StoredValue valueOf(const uint8_t* v) const {
        StoredValue out{};
        std::copy(v, v + m_bytes, out.begin());
        return out;
    }

    Status sampleProbes(const Octree& tree, const std::vector<size_t>& which, std::vector<float>& out) const;
    bool valuesReproduced(const Octree& tree, const Candidate& cand) const;
    std::vector<LeafSample> mergedLeaves(const std::vector<Candidate>& merged) const;
    using LevelNodes = std::vector<std::pair<uint64_t, Octree::NodeIndex>>;  // (cellKey, node), sorted
    std::vector<CellCoord> heldBeside(const Octree& tree, const std::vector<Candidate>& merged,
                                      const std::vector<uint64_t>& mergedKeys, const LevelNodes& levelNodes) const;
    Result<Octree> build(std::vector<LeafSample> leaves, const std::vector<CellCoord>& extraHeld) const;
    std::vector<size_t> probesNear(const std::vector<CellCoord>& changed, int depth) const;
    Status mergeLevel(int depth, Octree& tree, AdaptiveLevel& level, uint64_t& checks);

    const Octree& m_input;
    const ChannelLayout& m_layout;
    const int m_channels;
    const size_t m_bytes;
    const double m_limit;
    const OctreeLimits m_limits;
    const std::vector<uint8_t> m_averages;  // nodeAverages(m_input)

    std::vector<Vec3> m_probes;            // inside the cube, sorted
    std::vector<uint64_t> m_probeMorton;   // their cells' Morton codes at the finest depth
    std::vector<float> m_reference;        // the input's look-ups at m_probes, stored encoding
    std::vector<LeafSample> m_leaves;      // the current tree's leaves, depth-first
    NodeValues m_carried;                  // the current tree's held values, the input's mip values
    std::vector<uint8_t> m_levelAverages;  // per node of the current tree: the input's average of its cell
};

Status Merger::sampleProbes(const Octree& tree, const std::vector<size_t>& which, std::vector<float>& out) const {
    std::vector<double> xyz(which.size() * 3);
    for (size_t n = 0; n < which.size(); ++n)
        std::copy(m_probes[which[n]].begin(), m_probes[which[n]].end(), xyz.begin() + ptrdiff_t(3 * n));
    out.assign(which.size() * size_t(m_channels), 0.0f);
    const OctreeAccess access(tree);
    OCTEX_RETURN_IF_ERROR(sampleBatch(access, xyz.data(), which.size(), Filter::Smooth, out.data()));
    for (size_t n = 0; n < which.size(); ++n) toStoredSpace(m_layout, &out[n * size_t(m_channels)]);
    return Status::ok();
}

// Test (1): each present child against the virtual child the merged node
// gives it, its neighbours at the node's level as they will be.
bool Merger::valuesReproduced(const Octree& tree, const Candidate& cand) const {
    // Neighbour nodes counted with their average (their held value to be), the
    // candidate with its own: the leaf it would become.
    NeighbourhoodRule rule;
    rule.nodeValues = m_levelAverages.data();
    rule.virtualCells = false;
    RefinementNeighbourhood around = refinementNeighbourhood(tree, cand.cell, rule);
    around.set(m_layout, RefinementNeighbourhood::kCentre, averageOfNode(cand.node));
    const uint8_t mask = tree.childMask(cand.node);
    for (int c = 0; c < 8; ++c) {
        if (!(mask >> c & 1u)) continue;
        float rebuilt[4], stored[4];
        virtualChild(around, c, rebuilt);
        toStoredSpace(m_layout, rebuilt);
        decodeStoredScaled(m_layout, tree.leafValue(cand.node, c), stored);
        if (difference(m_channels, rebuilt, stored) > m_limit) return false;
    }
    return true;
}

// The current leaves with every merged node's children replaced by the node
// (children of a candidate are consecutive in depth-first order).
std::vector<LeafSample> Merger::mergedLeaves(const std::vector<Candidate>& merged) const {
    // Both lists are in depth-first order: walk them together.
    std::vector<LeafSample> out;
    out.reserve(m_leaves.size());
    size_t k = 0;
    bool emitted = false;  // merged[k] is in `out`
    for (const LeafSample& leaf : m_leaves) {
        while (k < merged.size() && depthFirstLess(merged[k].cell, leaf.cell) && !contains(merged[k].cell, leaf.cell)) {
            ++k;
            emitted = false;
        }
        if (k < merged.size() && contains(merged[k].cell, leaf.cell)) {
            if (!emitted) {
                LeafSample s;
                s.cell = merged[k].cell;
                s.value = valueOf(averageOfNode(merged[k].node));
                s.normalFlags = merged[k].flags;
                out.push_back(s);
                emitted = true;
            }
            continue;
        }
        out.push_back(leaf);
    }
    return out;
}

// Nodes at the merged level (levelNodes: their keys and numbers, sorted),
// beside a merged node, staying nodes, without a held value.
std::vector<CellCoord> Merger::heldBeside(const Octree& tree, const std::vector<Candidate>& merged,
                                          const std::vector<uint64_t>& mergedKeys, const LevelNodes& levelNodes) const {
    std::vector<std::vector<CellCoord>> found(merged.size());
    tbb::parallel_for(size_t(0), merged.size(), [&](size_t n) {
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const auto nb = offsetCell(merged[n].cell, dx, dy, dz);
                    if (!nb || (dx == 0 && dy == 0 && dz == 0)) continue;
                    const uint64_t key = cellKey(*nb);
                    const auto it = std::lower_bound(levelNodes.begin(), levelNodes.end(),
                                                     std::make_pair(key, Octree::NodeIndex(0)));
                    if (it == levelNodes.end() || it->first != key || tree.hasHeldValue(it->second)) continue;
                    if (!std::binary_search(mergedKeys.begin(), mergedKeys.end(), key)) found[n].push_back(*nb);
                }
    });
    std::vector<CellCoord> out;
    for (const auto& f : found) out.insert(out.end(), f.begin(), f.end());
    std::sort(out.begin(), out.end(), [](const CellCoord& a, const CellCoord& b) { return cellKey(a) < cellKey(b); });
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

Result<Octree> Merger::build(std::vector<LeafSample> leaves, const std::vector<CellCoord>& extraHeld) const {
    NodeValues carried = m_carried;
    for (const CellCoord& c : extraHeld) carried.held[cellKey(c)] = valueOf(average(c));
    return rebuildOctree(m_layout, m_input.root(), m_input.maxDepth(), std::move(leaves), carried, m_limits);
}

// The probes whose look-up a change of the cells `changed` (at `depth`) can
// alter: within two cells of one at that depth, so within one cell of its
// parent one level up.
std::vector<size_t> Merger::probesNear(const std::vector<CellCoord>& changed, int depth) const {
    std::vector<uint64_t> parents;
    for (const CellCoord& c : changed) parents.push_back(cellKey(c.parent()));
    std::sort(parents.begin(), parents.end());
    parents.erase(std::unique(parents.begin(), parents.end()), parents.end());
    std::vector<uint64_t> near;
    near.reserve(parents.size() * 27);
    for (const uint64_t key : parents)
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (const auto nb = offsetCell(cellFromKey(key), dx, dy, dz)) near.push_back(cellKey(*nb));
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    // A probe's cell key at depth - 1 from its Morton code at the finest depth.
    const int shift = 3 * (m_input.maxDepth() - depth + 1);
    const uint64_t depthBit = uint64_t(1) << (3 * (depth - 1));
    constexpr size_t kChunk = 16384;
    std::vector<std::vector<size_t>> chunks((m_probes.size() + kChunk - 1) / kChunk);
    tbb::parallel_for(size_t(0), chunks.size(), [&](size_t c) {
        for (size_t n = c * kChunk; n < std::min(m_probes.size(), (c + 1) * kChunk); ++n)
            if (std::binary_search(near.begin(), near.end(), depthBit | (m_probeMorton[n] >> shift)))
                chunks[c].push_back(n);
    });
    std::vector<size_t> out;
    for (const auto& c : chunks) out.insert(out.end(), c.begin(), c.end());
    return out;
}

Status Merger::mergeLevel(int depth, Octree& tree, AdaptiveLevel& level, uint64_t& checks) {
    std::vector<Candidate> cands;
    LevelNodes levelNodes;
    struct Finder {
        const Octree& t;
        int depth;
        std::vector<Candidate>& out;
        LevelNodes& nodes;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            if (cell.depth != depth) return;
            nodes.emplace_back(cellKey(cell), n);
            if (t.childMask(n) != 0 && t.interiorMask(n) == 0) out.push_back({cell, n, t.normalFlags(n)});
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    tree.visitDepthFirst(Finder{tree, depth, cands, levelNodes});
    std::sort(levelNodes.begin(), levelNodes.end());
    level.depth = depth;
    level.candidates = cands.size();
    if (cands.empty()) return Status::ok();
    struct LevelAverages {
        const Merger& merger;
        std::vector<uint8_t>& out;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            const uint8_t* a = merger.average(cell);
            std::copy(a, a + merger.m_bytes, out.begin() + ptrdiff_t(size_t(n) * merger.m_bytes));
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    m_levelAverages.assign(tree.nodeCount() * m_bytes, 0);
    tree.visitDepthFirst(LevelAverages{*this, m_levelAverages});

    std::vector<uint8_t> pass(cands.size());
    tbb::parallel_for(size_t(0), cands.size(), [&](size_t n) { pass[n] = valuesReproduced(tree, cands[n]); });
    std::vector<Candidate> merged;
    for (size_t n = 0; n < cands.size(); ++n)
        if (pass[n]) merged.push_back(cands[n]);
    level.valueRejected = cands.size() - merged.size();

    // Test (2): merge, check the probes around what changed, revert the
    // merges a failing probe blames, until none fails.
    std::vector<CellCoord> changed;
    for (const Candidate& c : merged) changed.push_back(c.cell);
    std::vector<uint64_t> keys;
    std::vector<CellCoord> held;
    std::vector<LeafSample> leaves;
    std::optional<Octree> next;
    std::vector<float> values;
    const RootCube& root = m_input.root();
    while (!merged.empty()) {
        keys.clear();
        for (const Candidate& c : merged) keys.push_back(cellKey(c.cell));
        std::sort(keys.begin(), keys.end());
        held = heldBeside(tree, merged, keys, levelNodes);
        leaves = mergedLeaves(merged);
        OCTEX_ASSIGN_OR_RETURN(next, build(leaves, held));

        const std::vector<size_t> which = probesNear(changed, depth);
        OCTEX_RETURN_IF_ERROR(sampleProbes(*next, which, values));
        checks += which.size();
        ++level.passes;
        std::vector<uint8_t> fails(which.size());
        tbb::parallel_for(size_t(0), which.size(), [&](size_t n) {
            const float* ref = &m_reference[which[n] * size_t(m_channels)];
            fails[n] = difference(m_channels, &values[n * size_t(m_channels)], ref) > m_limit;
        });
        std::vector<uint64_t> revert;
        for (size_t n = 0; n < which.size(); ++n) {
            if (!fails[n]) continue;
            const CellCoord at = *root.cellAt(m_probes[which[n]], depth);
            // Its own cell, else the merged cells one away, else two away: a
            // merge changes look-ups within one cell of it, the held values it
            // brings within one cell of their nodes, so one of these is the cause.
            for (int r = 0; r <= 2; ++r) {
                size_t found = 0;
                for (int dz = -r; dz <= r; ++dz)
                    for (int dy = -r; dy <= r; ++dy)
                        for (int dx = -r; dx <= r; ++dx) {
                            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
                            const auto nb = offsetCell(at, dx, dy, dz);
                            if (!nb || !std::binary_search(keys.begin(), keys.end(), cellKey(*nb))) continue;
                            revert.push_back(cellKey(*nb));
                            ++found;
                        }
                if (found) break;
            }
        }
        if (revert.empty()) break;
        std::sort(revert.begin(), revert.end());
        revert.erase(std::unique(revert.begin(), revert.end()), revert.end());
        level.lookupReverted += revert.size();
        changed.clear();
        std::vector<Candidate> kept;
        for (const Candidate& c : merged) {
            if (std::binary_search(revert.begin(), revert.end(), cellKey(c.cell)))
                changed.push_back(c.cell);
            else
                kept.push_back(c);
        }
        merged = std::move(kept);
    }
    level.merged = merged.size();
    if (merged.empty()) return Status::ok();
    m_leaves = std::move(leaves);
    for (const Candidate& c : merged) m_carried.held.erase(cellKey(c.cell));
    for (const CellCoord& c : held) m_carried.held.emplace(cellKey(c), valueOf(average(c)));
    tree = std::move(*next);
    return Status::ok();
}

Result<Octree> Merger::run(const std::vector<Vec3>& probes, AdaptiveReport& report) {
    const RootCube& root = m_input.root();
    const int maxDepth = m_input.maxDepth();
    // Probes in a canonical order (Morton at the finest depth, then by
    // coordinates): coherent for the Sampler, and the result does not depend
    // on the order they were given in.
    std::vector<std::pair<uint64_t, Vec3>> sorted;
    for (const Vec3& p : probes)
        if (const auto cell = root.cellAt(p, maxDepth)) sorted.emplace_back(mortonEncode(cell->i, cell->j, cell->k), p);
    std::sort(sorted.begin(), sorted.end());
    for (const auto& s : sorted) {
        m_probeMorton.push_back(s.first);
        m_probes.push_back(s.second);
    }
    std::vector<size_t> all(m_probes.size());
    for (size_t n = 0; n < all.size(); ++n) all[n] = n;
    OCTEX_RETURN_IF_ERROR(sampleProbes(m_input, all, m_reference));

    m_leaves = collectLeaves(m_input);
    // Held and mip values stay on the nodes that remain. Normal flags are not
    // carried: buildOctree() ORs them up from the leaves, each carrying its
    // parent's (a merged leaf, those of the node it was).
    m_carried = collectNodeValues(m_input);
    m_carried.normalFlags.clear();

    Octree tree = m_input;
    uint64_t checks = 0;
    for (int depth = m_input.stats().deepestLeaf - 1; depth >= 1; --depth) {
        AdaptiveLevel level;
        OCTEX_RETURN_IF_ERROR(mergeLevel(depth, tree, level, checks));
        if (level.candidates) report.levels.push_back(level);
    }
    std::vector<float> after;
    OCTEX_RETURN_IF_ERROR(sampleProbes(tree, all, after));
    double sum = 0.0;
    for (size_t n = 0; n < all.size(); ++n) {
        const size_t at = n * size_t(m_channels);
        const double d = difference(m_channels, &after[at], &m_reference[at]);
        report.maxLookupChange = std::max(report.maxLookupChange, d);
        sum += d;
    }
    report.meanLookupChange = all.empty() ? 0.0 : sum / double(all.size());
    report.probes = m_probes.size();
    report.probeChecks = checks;
    report.leavesBefore = m_input.leafCount();
    report.leavesAfter = tree.leafCount();
    for (const auto& held : m_carried.held)
        report.heldValuesAdded += !m_input.hasHeldValue(m_input.locate(cellFromKey(held.first)).node);
    return tree;
}

// A colour source for a rasterization wanted only for its centroids.
class NoColourSource final : public ColorSource {
public:
    void sample(const SurfaceSample*, size_t, float*) const override {}
};

}  // namespace

Result<Octree> mergeAdaptive(const Octree& tree, const std::vector<Vec3>& probes, const AdaptiveOptions& options,
                             AdaptiveReport* report, const OctreeLimits& limits) {
    if (!std::isfinite(options.tolerance) || options.tolerance < 0.0)
        return invalidArgument("adaptive tolerance " + std::to_string(options.tolerance) + ": must be finite and >= 0");
    AdaptiveReport local;
    Merger merger(tree, options, limits);
    return merger.run(probes, report ? *report : local);
}

Result<std::vector<Vec3>> surfaceCentroids(const BakeInput& input, const OctreeLimits& limits) {
    RasterInput raster;
    for (size_t pi = 0; pi < input.primitives.size(); ++pi) {
        const TriangleMesh* mesh = input.primitives[pi].mesh;
        if (!mesh) return invalidArgument("primitive " + std::to_string(pi) + ": no mesh");
        for (const auto& t : mesh->triangles) {
            RasterTriangle tri;
            for (int v = 0; v < 3; ++v) {
                const auto& p = mesh->positions[t[size_t(v)]];
                tri[size_t(v)] = {p[0], p[1], p[2]};
            }
            raster.triangles.push_back(tri);
        }
    }
    raster.layout = ChannelLayout{3, SampleType::F32, ColorSpace::Data, Role::Other, false};
    raster.root = input.root;
    raster.triangleDepths = triangleDepths(input);
    raster.depth = deepestDepth(input);
    const NoColourSource source;
    raster.color = &source;
    RasterOptions options;
    options.samplesPerEdge = 1;  // the colour is not wanted: the fewest samples
    options.limits = limits;
    std::vector<Vec3> out;
    OCTEX_RETURN_IF_ERROR(rasterizeSurfaces(raster, options, nullptr, &out).status());
    return out;
}

}  // namespace octex
