// Mip values: the filtered averages minification reads (paper §3.5, DESIGN.md
// §2, §4), and the normal flags made consistent up the tree.
//
// A node's mip value is the average, in linear light, of the surface below
// it: of its children, each weighted by the surface it holds. A leaf at depth
// d stands for a piece of surface of about its cell's cross-section, so it
// weighs 4^(maxDepth - d); a node weighs the sum of its children. Averages of
// averages are carried at full precision and each node's value is encoded
// (rounded to the layout) on its own, so the result does not depend on how
// deep the tree is. Channels are averaged as stored (alpha is not
// premultiplied), as uv2oct averages the source maps.
//
// `oct-mip` and `oct-pack` (which fills in the mip values a render file
// needs) both use computeMipValues(), so they agree bit for bit.
//
// Normal flags (paper §3.5.2) describe the surface inside a node. A leaf
// stores none (octree.h): the flags of a node that has leaf children are the
// only record of those leaves' surface. orNormalFlagsUp() makes every node's
// flags the OR of what lies below it, from those deepest records up.
//
// Validity for minification (paper §3.5.2, Fig. 5). A node whose flags hold
// both directions of an axis holds surface facing opposite ways (the two sides
// of a thin sheet): its average mixes colours that are never seen together,
// so minification must not use it and continues to its children instead,
// unless every leaf below it lies within a bleed tolerance of its mip value
// (then the average shows no colour that is not there). minifiableNodes()
// applies the rule; OctreeAccess (lookup.h) and oct-pack, which stores the
// result in a .octr, both call it.
//
// Thread safety: the functions change or read only the tree passed in (no
// other thread may use a tree being changed).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "octex/cell.h"

#include <unordered_set>

#include "octex/octree.h"

namespace octex {

/// Gives every interior node that has no mip value one (the average above);
/// nodes that have one keep it, and their parents average it as stored.
/// Returns how many values were computed. Deterministic; changes no held
/// value, leaf or flag, so no point look-up.
size_t computeMipValues(Octree& tree);

/// The average above for every node, encoded as computeMipValues() would set
/// it, but over the leaves alone: mip values already present are ignored.
/// `bytesPerValue()` bytes per node, indexed by node number. (`uv2oct
/// --adaptive` uses it for the values of merged leaves and held values.)
std::vector<uint8_t> nodeAverages(const Octree& tree);

/// Gives the nodes whose cellKey() is in `nodeKeys` the average of the leaves
/// below them (nodeAverages()) as mip value: the mip values of subtrees whose
/// leaves changed (culling, painting). Returns how many nodes it set.
size_t recomputeMipValues(Octree& tree, const std::unordered_set<uint64_t>& nodeKeys);

/// ORs the normal flags up the tree, bottom-up: every node gets the OR of its
/// interior children's flags (as set by this pass) and, when it has at least
/// one leaf child, of the flags it carries itself, which stand for its leaves'
/// surface. A node with no leaf child so ends with exactly the OR of its
/// children's, and a node with leaf children keeps every flag it had. This is
/// what buildOctree() gives collectLeaves(tree) (each leaf carrying its
/// parent's flags): a tree built by buildOctree() is left as it is, and a
/// second call changes nothing. A flag that is set on a node with leaf
/// children stays set even where no surface has that direction: the tree
/// does not say which leaves it came from. Returns how many nodes' flags
/// changed. Changes no cell or value, so no look-up.
size_t orNormalFlagsUp(Octree& tree);

/// The default bleed tolerance: one 8-bit code value, per channel, in the
/// stored encoding scaled to [0,1] (DESIGN.md §12.1).
inline constexpr double kDefaultBleedTolerance = 1.0 / 255.0;
/// Added to every bleed comparison: the single-precision rounding of decoding.
inline constexpr double kBleedFloatSlack = 1e-6;

/// Whether normal flags hold both directions of some axis (paper Fig. 5).
inline bool hasOpposingNormals(uint8_t flags) {
    return (flags & 0x03u) == 0x03u || (flags & 0x0cu) == 0x0cu || (flags & 0x30u) == 0x30u;
}

/// Which nodes minification may stop at.
struct Minifiability {
    /// Per node: it has a mip value, and either hasOpposingNormals() is false
    /// for its flags or every leaf below it is within the tolerance of that
    /// value on every channel.
    std::vector<bool> valid;
    /// Nodes that are not valid, by depth (the root at 0), and in all.
    std::array<uint64_t, kMaxDepth + 1> invalidPerDepth{};
    uint64_t invalid = 0;
};

/// Applies the rule above with `bleedTolerance` (stored encoding scaled to
/// [0,1], plus kBleedFloatSlack): 0 exempts only nodes whose leaves all equal
/// their mip value, infinity every node that has a mip value (validity
/// switched off). A leaf channel that is NaN is never within it. A tolerance
/// that is NaN or negative counts as 0.
Minifiability minifiableNodes(const Octree& tree, double bleedTolerance);

}  // namespace octex
