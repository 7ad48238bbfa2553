// Mip values: the filtered averages minification reads (paper §3.5, DESIGN.md §2, §4).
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

}  // namespace octex
