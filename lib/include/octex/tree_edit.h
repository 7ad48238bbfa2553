// Editing a tree (DESIGN.md §2): its leaves as LeafSamples, filtering them,
// the node values a rebuild carries over, refining leaves into the values the
// look-up's refinement gives them, and merging two trees.
//
// One rebuild. A tree's cells cannot be changed in place (its arrays are in
// canonical depth-first layout, octree.h), so every edit collects the leaves
// and node values it keeps, changes them, and builds a new tree with
// rebuildOctree(): buildOctree() plus the node values put back on the nodes
// that still exist. The adaptive merge (adaptive.h) and culling (cull.h)
// edit this way, and painting (issue 14) and farm merges are meant to. (oct-mip
// changes no cell: it sets mip values and flags in place, mip.h.)
//
// One refinement rule. virtualChild() is the value the look-up's
// tri-quadratic refinement (refinement.h, lookup.h) gives a child of a cell
// from the 3×3×3 cells around that cell at its level; both the adaptive
// merge's stored-value test and refineLeaves() call it.
//
// Determinism: every result depends only on the arguments (not on the thread
// count, nor on the iteration order of the maps in NodeValues).
// Thread safety: no function keeps state; the trees passed in are only read
// (other threads may read them too, none may change them meanwhile). Builds
// sort on the caller's oneTBB arena (buildOctree()).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/octree.h"
#include "octex/status.h"

namespace octex {

/// One stored value of a layout: the first bytesPerValue() bytes are used.
using StoredValue = std::array<uint8_t, 16>;

/// The node values a rebuild puts back, each keyed by cellKey() of its node's cell.
struct NodeValues {
    std::unordered_map<uint64_t, StoredValue> held;
    std::unordered_map<uint64_t, StoredValue> mip;
    /// Normal flags that replace those buildOctree() ORs up from the leaves.
    std::unordered_map<uint64_t, uint8_t> normalFlags;
};

/// Every leaf of `tree` in depth-first order, each with the normal flags of
/// its parent node (a leaf stores none of its own, octree.h), so that a
/// rebuild ORs them into the same nodes again.
std::vector<LeafSample> collectLeaves(const Octree& tree);

/// A test on a leaf: its cell and stored value (`bytesPerValue()` bytes).
using LeafPredicate = std::function<bool(const CellCoord& cell, const uint8_t* value)>;

/// The leaves `keep` accepts, in their order. `keep` is called once per leaf,
/// on the calling thread.
std::vector<LeafSample> filterLeaves(std::vector<LeafSample> leaves, const LeafPredicate& keep);

/// Every node's held value, mip value and normal flags, keyed by its cell.
NodeValues collectNodeValues(const Octree& tree);

/// The tree holding exactly `leaves` (buildOctree()), then, for every entry of
/// `carried` whose cell is an interior node of that tree, the node's held
/// value, mip value or normal flags set from it. Entries whose cell is a leaf,
/// empty, or inside a leaf of the new tree are dropped. A node without a
/// carried normal-flags entry keeps the OR buildOctree() gives it.
/// InvalidArgument for a key of `carried` that is not a cellKey().
/// rebuildOctree(layout, root, maxDepth, collectLeaves(t), collectNodeValues(t))
/// equals t. Errors: those of buildOctree() (InvalidArgument for a bad
/// layout, cube, depth or cell, LimitExceeded past `limits`).
Result<Octree> rebuildOctree(const ChannelLayout& layout, const RootCube& root, int maxDepth,
                             std::vector<LeafSample> leaves, const NodeValues& carried,
                             const OctreeLimits& limits = {});

/// `tree` with only the leaves `keep` accepts (called once per leaf). Nodes
/// that still hold a leaf keep their held value, mip value and normal flags
/// as they were (flags of the surface dropped stay set, so they still bound
/// the surface's normals; mip values are not recomputed); the others go.
/// LimitExceeded past `limits`.
Result<Octree> filterOctree(const Octree& tree, const LeafPredicate& keep, const OctreeLimits& limits = {});

/// Held values where the tree changes depth (DESIGN.md §2, §7): every interior
/// node without a held value that has, among the 26 cells around it at its
/// level, a leaf of that depth or a cell inside a shallower leaf, gets its
/// average (nodeAverages(), mip.h) as held value. A look-up on the coarse side
/// of the change then refines its virtual cells with the node's colour
/// instead of an empty cell. A tree whose leaves all lie at one depth has no
/// such node and is left as it is. Changes no cell or leaf value. Returns how
/// many held values it set. (uv2oct's local depths: rasterizeSurface() calls
/// it when its triangles have several depths.)
size_t holdValuesBesideLeaves(Octree& tree);

/// The 3×3×3 cells around a cell at its level, as the refinement reads them:
/// linear colour premultiplied by coverage, and coverage (1 for a value, 0
/// for an empty cell, anything between for a virtual cell).
struct RefinementNeighbourhood {
    /// Slot of the cell at offset (dx, dy, dz), each in -1..1: x fastest.
    static constexpr int slot(int dx, int dy, int dz) { return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1); }
    static constexpr int kCentre = 13;

    int channels = 0;
    std::array<std::array<float, 4>, 27> linear{};
    std::array<float, 27> coverage{};

    /// Gives a slot the (decoded) stored value `value`, coverage 1.
    void set(const ChannelLayout& layout, int slot, const uint8_t* value);
};

/// How refinementNeighbourhood() reads the cells around a cell.
struct NeighbourhoodRule {
    /// bytesPerValue() bytes per node number of the tree (as nodeAverages()
    /// returns): the value of a node that has no held value. nullptr: such a
    /// node is empty, as the look-up reads it.
    const uint8_t* nodeValues = nullptr;
    /// A cell inside a shallower leaf or empty cell is the virtual cell the
    /// look-up makes there (true: refined down from the cells around it,
    /// level by level), or else stands in with that leaf's value or nothing
    /// (false: the adaptive merge's estimate, adaptive.h).
    bool virtualCells = true;
};

/// The neighbourhood of `cell` (at its own depth) in `tree`: a leaf at that
/// depth gives its value, a node its held value (or as `rule` says), an empty
/// cell at that depth or one outside the cube nothing, a cell inside a
/// shallower leaf or empty cell as `rule` says. Precondition: cell is a
/// valid cell at depth 0..kMaxDepth.
RefinementNeighbourhood refinementNeighbourhood(const Octree& tree, const CellCoord& cell,
                                                const NeighbourhoodRule& rule = {});

/// Child `child` (0..7) of the neighbourhood's centre, as the look-up refines
/// it: per axis 3/4 of the centre's row and 1/4 of the one toward the child's
/// side (RefinementWeights<3>), in premultiplied colour and coverage. Returns
/// its coverage; `out` gets `around.channels` floats of colour divided by the
/// coverage, NaN in every channel where the coverage is 0.
float virtualChild(const RefinementNeighbourhood& around, int child, float* out);

/// `tree` with every leaf of `leaves` replaced by a node holding its old value
/// as held value, whose eight children are leaves holding virtualChild() of
/// the leaf's neighbourhood as the look-up reads it (the default
/// NeighbourhoodRule), encoded into the layout, each with the normal flags of
/// the leaf's parent. All are refined against `tree` as given (for leaves of
/// one depth the same as one at a time: a refined neighbour's held value is
/// its old value; a neighbour refined first at another depth would be read
/// as its quantized, fully covered children instead of its virtual cells).
/// Look-ups in a refined cell are unchanged within float rounding and the
/// layout's quantizing, except where the refinement gives a child partial
/// coverage (beside empty cells, nodes without a held value or the cube's
/// faces): the child is stored fully covered, which changes look-ups as
/// DESIGN.md §3 measures. A cell listed twice counts once.
/// InvalidArgument for a cell that is not a leaf of `tree` or is at
/// maxDepth(); LimitExceeded past `limits`.
Result<Octree> refineLeaves(const Octree& tree, const std::vector<CellCoord>& leaves, const OctreeLimits& limits = {});

/// `tree` with every leaf inside which `finer` has a node (finer cells)
/// refined by refineLeaves(), level by level, until none is; only leaves
/// `mayRefine` accepts (empty: all) are refined, and so are their pieces.
/// `refined`, when given, gets the number of leaves refined. The trees must
/// share root cube and max depth. Errors as refineLeaves().
Result<Octree> refineWhereFiner(Octree tree, const Octree& finer, const LeafPredicate& mayRefine = {},
                                const OctreeLimits& limits = {}, uint64_t* refined = nullptr);

/// `tree` with max depth `maxDepth` (>= the depth of its deepest leaf), its
/// leaves and node values unchanged (rebuildOctree()).
Result<Octree> withMaxDepth(const Octree& tree, int maxDepth, const OctreeLimits& limits = {});

/// `over` merged onto `under` (same layout, root cube and max depth):
///  - every leaf of `over` is in the result;
///  - a leaf of `under` is kept where `over` has nothing at its cell or
///    above or below it; it is dropped under a leaf of `over` (at its cell or
///    above); where `over` has finer leaves inside it, it is refined
///    (refineLeaves(), repeatedly) until every piece is a leaf of `over`, or
///    holds none of them and stays with its virtual value;
///  - held values of both trees stay on the nodes that remain, `over`'s where
///    both have one (a refined leaf's old value counts as `under`'s); normal
///    flags are the OR of both trees' at a node; mip values are not carried
///    (the surface below a node has changed: computeMipValues() again).
/// The merge of two trees where no leaf of one is at, inside or above a leaf
/// of the other is their union (without mip values). InvalidArgument when the
/// layouts, root cubes or max depths differ; LimitExceeded past `limits`.
Result<Octree> mergeOctrees(const Octree& under, const Octree& over, const OctreeLimits& limits = {});

}  // namespace octex
