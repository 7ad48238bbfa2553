// Adaptive resolution: merging children that their parent reconstructs
// (paper §5, DESIGN.md §2, §7; `uv2oct --adaptive`).
//
// The merge. Bottom-up, one level at a time from the deepest, every node whose
// present children are all leaves is a candidate to become a leaf holding its
// average (the surface-weighted linear-light average of the input's leaves
// below it, mip.h's nodeAverages()). A look-up then makes the cell's children
// virtual (lookup.h): each is the refinement, with weights 3/4 and 1/4 per
// axis, of the 2×2×2 cells around it at the node's level, in premultiplied
// colour and coverage: a leaf gives its value, a node its held value, an empty
// cell nothing. A candidate is merged when both hold:
//  1. Stored values: every present child's stored value is within the
//     tolerance of the virtual child that replaces it (neighbour nodes counted
//     with their average, which they get as held value below).
//  2. Look-ups: at every probe point (a point on the surface inside each
//     input leaf: surfaceCentroids()), the Smooth look-up of the merged
//     texture is within the tolerance of the input texture's look-up there.
//     Probes are checked with the real Sampler on the texture with the whole
//     level merged; a probe over the tolerance reverts the merge of its own
//     cell at that level, or else the merged cells next to it (one cell away,
//     then two: no merge further away changes its look-up), and the probes
//     around the reverted cells are checked again until none fails. So the
//     bound holds exactly at every probe, whatever the merges beside it.
// Differences are taken per channel in the stored encoding scaled to [0,1]
// (sRGB channels sRGB-encoded: 0.5/255 is half an 8-bit code value, DESIGN.md
// §12), with kAdaptiveFloatSlack added for the look-up's float arithmetic, so
// that a constant region still merges at tolerance 0 while any difference of
// one 8-bit or 16-bit code value does not.
//
// Held values. A node that stays a node beside a merged leaf (one of the 26
// cells around it at its level) gets its average as held value (unless it
// has one), so look-ups in the merged leaf see its colour rather than an
// empty cell (DESIGN.md §2). Held and mip values of the input stay on the
// nodes that remain; normal flags stay as they were (a merged leaf's are
// those of the node it was, ORed upward). Every tree of the merge is built
// by rebuildOctree(), and test (1)'s virtual children are virtualChild()'s
// (tree_edit.h).
//
// Between probes nothing is checked: on the real models the Smooth look-up
// at random surface points moved by up to 1.5–2× the tolerance at 1/255 and
// 1.2× at 4/255, with the same mean as at the probes (tests/unit/adaptive_test.cpp).
// WaterBottle at its texel-matched depth 10, tolerance 1/255: 2,358,378 →
// 844,039 leaves (9.4 → 3.8 MB), mean change at the probes 0.00045; the
// merge costs about 2.5× the bake (most of it the probes' look-ups: the
// input's, those of every pass, and the final report's).
//
// Determinism: the result depends only on the input tree, the probes (as a
// set: their order does not matter) and the options, not on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/octree.h"
#include "octex/status.h"
#include "octex/uv_bake.h"

namespace octex {

/// The default tolerance: one 8-bit code value.
inline constexpr double kAdaptiveDefaultTolerance = 1.0 / 255.0;
/// Added to every comparison: the single-precision rounding of a look-up's sums.
inline constexpr double kAdaptiveFloatSlack = 1e-6;

struct AdaptiveOptions {
    /// Largest change allowed, per channel, in the stored encoding scaled to
    /// [0,1]. Finite and >= 0.
    double tolerance = kAdaptiveDefaultTolerance;
};

/// What happened at one depth: nodes of that depth that were candidates.
struct AdaptiveLevel {
    int depth = 0;
    uint64_t candidates = 0;
    uint64_t valueRejected = 0;   ///< failed the stored-value test (1)
    uint64_t lookupReverted = 0;  ///< passed (1), reverted by the look-up test (2)
    uint64_t merged = 0;          ///< became leaves
    int passes = 0;               ///< trees built and probed for test (2)
};

struct AdaptiveReport {
    uint64_t leavesBefore = 0, leavesAfter = 0;
    uint64_t heldValuesAdded = 0;       ///< held values of the result the input did not have
    std::vector<AdaptiveLevel> levels;  ///< deepest first, only depths with candidates
    uint64_t probes = 0;                ///< probe points inside the root cube
    uint64_t probeChecks = 0;           ///< look-ups run to test merges
    /// Over the probes, the largest channel difference between the merged and
    /// the input texture's Smooth look-ups (stored encoding, [0,1]): the
    /// largest, and the mean of each probe's largest.
    double maxLookupChange = 0.0, meanLookupChange = 0.0;
};

/// Merges `tree` as described above, checking look-ups at `probes` (texture
/// space; points outside the root cube are ignored). InvalidArgument for a
/// negative or non-finite tolerance; LimitExceeded past `limits`.
Result<Octree> mergeAdaptive(const Octree& tree, const std::vector<std::array<double, 3>>& probes,
                             const AdaptiveOptions& options, AdaptiveReport* report = nullptr,
                             const OctreeLimits& limits = {});

/// One probe per leaf a bake of `input` makes (its depths, triangleDepths()): the
/// area-weighted centroid of the surface inside it (rasterizeSurfaces'
/// centroids: exact for flat pieces; on a curved one it lies within the
/// sagitta of the surface), in the bake's leaf order. bakeUvMapSet() gives
/// the same points from the bake itself. The rasterizer's errors.
Result<std::vector<std::array<double, 3>>> surfaceCentroids(const BakeInput& input, const OctreeLimits& limits = {});

}  // namespace octex
