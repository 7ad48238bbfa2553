// Procedural octree textures: known colour functions on the cells of simple
// surfaces, for the demo, tests and benchmarks.
#pragma once

#include <array>

#include "octex/octree.h"
#include "octex/status.h"

namespace octex {

/// The unit sphere's linear-light colour at a point (used at the point's
/// direction from the centre): a hue wheel around the y axis, brightness rising
/// with latitude, and a checker of 16 × 8 squares in longitude and latitude.
std::array<float, 3> sphereShellColor(const std::array<double, 3>& p);

/// An RGB8, sRGB, baseColor texture on the shell of the unit sphere: every
/// cell at `depth` (1..kMaxDepth) whose closed box meets the sphere is a leaf
/// holding sphereShellColor() at its centre, with the normal flag of the
/// sphere's normal there; the root cube is RootCube::around the sphere's
/// bounding box [-1,1]³. The same depth gives the same tree. Parallel (oneTBB).
/// InvalidArgument for a depth out of range; LimitExceeded past `limits`.
Result<Octree> makeSphereShellTexture(int depth, const OctreeLimits& limits = {});

}  // namespace octex
