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
// Thread safety: the functions change or read only the tree passed in (no
// other thread may use a tree being changed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

}  // namespace octex
