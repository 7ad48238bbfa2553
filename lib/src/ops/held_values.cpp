// holdValuesBesideLeaves: held values where a tree changes depth (tree_edit.h).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

#include "octex/mip.h"
#include "octex/tree_edit.h"

namespace octex {

size_t holdValuesBesideLeaves(Octree& tree) {
    // Only a node at least as deep as the shallowest leaf can have a leaf, or a
    // cell inside one, beside it at its own level.
    const OctreeStats stats = tree.stats();
    int shallowestLeaf = kMaxDepth + 1;
    for (int d = kMaxDepth; d >= 0; --d)
        if (stats.leavesPerDepth[size_t(d)] > 0) shallowestLeaf = d;
    struct NodeCell {
        Octree::NodeIndex node;
        CellCoord cell;
    };
    std::vector<NodeCell> candidates;
    struct Collect {
        const Octree& tree;
        int shallowest;
        std::vector<NodeCell>& out;
        void node(Octree::NodeIndex n, const CellCoord& cell) {
            if (cell.depth >= shallowest && !tree.hasHeldValue(n)) out.push_back({n, cell});
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    tree.visitDepthFirst(Collect{tree, shallowestLeaf, candidates});
    if (candidates.empty()) return 0;

    std::vector<uint8_t> beside(candidates.size(), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, candidates.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c != r.end(); ++c) {
            const CellCoord& cell = candidates[c].cell;
            for (int dz = -1; dz <= 1 && !beside[c]; ++dz)
                for (int dy = -1; dy <= 1 && !beside[c]; ++dy)
                    for (int dx = -1; dx <= 1 && !beside[c]; ++dx) {
                        if (dx == 0 && dy == 0 && dz == 0) continue;
                        const std::optional<CellCoord> next = offsetCell(cell, dx, dy, dz);
                        if (next && tree.locate(*next).kind == Octree::Location::Kind::Leaf) beside[c] = 1;
                    }
        }
    });
    const std::vector<uint8_t> averages = nodeAverages(tree);
    size_t set = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
        if (!beside[c]) continue;
        tree.setHeldValue(candidates[c].node, &averages[candidates[c].node * tree.bytesPerValue()]);
        ++set;
    }
    return set;
}

}  // namespace octex
