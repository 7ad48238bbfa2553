// Collecting, filtering, rebuilding and merging trees (the refinement is in refine.cpp).
#include "octex/tree_edit.h"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

namespace octex {

namespace {

StoredValue storedValue(const uint8_t* value, size_t bytes) {
    StoredValue out{};
    std::copy(value, value + bytes, out.begin());
    return out;
}

// Whether `key` is cellKey() of a cell of depth 0..kMaxDepth: a 1 bit above 3·depth bits.
bool isCellKey(uint64_t key) {
    if (key == 0) return false;
    const int topBit = 63 - __builtin_clzll(key);
    return topBit % 3 == 0 && topBit / 3 <= kMaxDepth;
}

template <typename Value>
Status checkKeys(const std::unordered_map<uint64_t, Value>& values, const char* what) {
    for (const auto& entry : values)
        if (!isCellKey(entry.first))
            return invalidArgument(std::string("carried ") + what + " keyed by " + std::to_string(entry.first) +
                                   ", which is not a cell key");
    return Status::ok();
}

// The node of `tree` at `key`'s cell, or nothing when that cell is not an interior node.
std::optional<Octree::NodeIndex> nodeAt(const Octree& tree, uint64_t key) {
    const Octree::Location loc = tree.locate(cellFromKey(key));
    if (loc.kind != Octree::Location::Kind::Node) return std::nullopt;
    return loc.node;
}

}  // namespace

std::vector<LeafSample> collectLeaves(const Octree& tree) {
    struct Collector {
        const Octree& tree;
        std::vector<LeafSample>& out;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex parent, int, const CellCoord& cell, const uint8_t* value) {
            LeafSample s;
            s.cell = cell;
            s.value = storedValue(value, tree.bytesPerValue());
            s.normalFlags = tree.normalFlags(parent);
            out.push_back(s);
        }
    };
    std::vector<LeafSample> out;
    out.reserve(tree.leafCount());
    tree.visitDepthFirst(Collector{tree, out});
    return out;
}

std::vector<LeafSample> filterLeaves(std::vector<LeafSample> leaves, const LeafPredicate& keep) {
    leaves.erase(std::remove_if(leaves.begin(), leaves.end(),
                                [&](const LeafSample& s) { return !keep(s.cell, s.value.data()); }),
                 leaves.end());
    return leaves;
}

NodeValues collectNodeValues(const Octree& tree) {
    struct Collector {
        const Octree& tree;
        NodeValues& out;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            const uint64_t key = cellKey(cell);
            if (const uint8_t* held = tree.heldValue(n)) out.held.emplace(key, storedValue(held, tree.bytesPerValue()));
            if (const uint8_t* mip = tree.mipValue(n)) out.mip.emplace(key, storedValue(mip, tree.bytesPerValue()));
            out.normalFlags.emplace(key, tree.normalFlags(n));
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    NodeValues out;
    tree.visitDepthFirst(Collector{tree, out});
    return out;
}

Result<Octree> rebuildOctree(const ChannelLayout& layout, const RootCube& root, int maxDepth,
                             std::vector<LeafSample> leaves, const NodeValues& carried, const OctreeLimits& limits) {
    OCTEX_RETURN_IF_ERROR(checkKeys(carried.held, "held value"));
    OCTEX_RETURN_IF_ERROR(checkKeys(carried.mip, "mip value"));
    OCTEX_RETURN_IF_ERROR(checkKeys(carried.normalFlags, "normal flags"));
    OCTEX_ASSIGN_OR_RETURN(Octree tree, buildOctree(layout, root, maxDepth, std::move(leaves), limits));
    // Each entry sets a node of its own, so the maps' order does not matter.
    for (const auto& [key, value] : carried.held)
        if (const auto n = nodeAt(tree, key)) tree.setHeldValue(*n, value.data());
    for (const auto& [key, value] : carried.mip)
        if (const auto n = nodeAt(tree, key)) tree.setMipValue(*n, value.data());
    for (const auto& [key, flags] : carried.normalFlags)
        if (const auto n = nodeAt(tree, key)) tree.setNormalFlags(*n, flags);
    return tree;
}

Result<Octree> filterOctree(const Octree& tree, const LeafPredicate& keep, const OctreeLimits& limits) {
    return rebuildOctree(tree.layout(), tree.root(), tree.maxDepth(), filterLeaves(collectLeaves(tree), keep),
                         collectNodeValues(tree), limits);
}

Result<Octree> refineWhereFiner(Octree tree, const Octree& finer, const LeafPredicate& mayRefine,
                                const OctreeLimits& limits, uint64_t* refined) {
    uint64_t count = 0;
    for (;;) {  // one level per pass
        std::vector<CellCoord> cells;
        for (const LeafSample& s : collectLeaves(tree))
            if (finer.locate(s.cell).kind == Octree::Location::Kind::Node &&
                (!mayRefine || mayRefine(s.cell, s.value.data())))
                cells.push_back(s.cell);
        if (cells.empty()) break;
        count += cells.size();
        OCTEX_ASSIGN_OR_RETURN(tree, refineLeaves(tree, cells, limits));
    }
    if (refined != nullptr) *refined = count;
    return tree;
}

Result<Octree> withMaxDepth(const Octree& tree, int maxDepth, const OctreeLimits& limits) {
    if (maxDepth == tree.maxDepth()) return tree;
    return rebuildOctree(tree.layout(), tree.root(), maxDepth, collectLeaves(tree), collectNodeValues(tree), limits);
}

Result<Octree> mergeOctrees(const Octree& under, const Octree& over, const OctreeLimits& limits) {
    if (under.layout() != over.layout()) return invalidArgument("merged trees have different channel layouts");
    if (under.root() != over.root()) return invalidArgument("merged trees have different root cubes");
    if (under.maxDepth() != over.maxDepth())
        return invalidArgument("merged trees have different maximum depths (" + std::to_string(under.maxDepth()) +
                               " and " + std::to_string(over.maxDepth()) + ")");
    OCTEX_ASSIGN_OR_RETURN(const Octree refined, refineWhereFiner(under, over, {}, limits));
    std::vector<LeafSample> leaves = filterLeaves(collectLeaves(refined), [&](const CellCoord& cell, const uint8_t*) {
        return over.locate(cell).kind == Octree::Location::Kind::Empty;
    });
    const std::vector<LeafSample> overLeaves = collectLeaves(over);
    leaves.insert(leaves.end(), overLeaves.begin(), overLeaves.end());

    NodeValues carried = collectNodeValues(over);
    carried.mip.clear();
    NodeValues underValues = collectNodeValues(refined);
    carried.held.merge(underValues.held);  // keeps `over`'s where both have one
    for (const auto& [key, flags] : underValues.normalFlags) carried.normalFlags[key] |= flags;
    return rebuildOctree(under.layout(), under.root(), under.maxDepth(), std::move(leaves), carried, limits);
}

}  // namespace octex
