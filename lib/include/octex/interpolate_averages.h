// Interpolated values (uv2oct's default, `--values interpolate`; DESIGN.md §7):
// leaf values whose Smooth look-up at each leaf's surface centroid gives back
// that leaf's average, instead of the averages themselves.
//
// Why. A bake stores in each leaf the area-weighted average of its map over
// the surface inside the cell (uv_bake.h). The Smooth look-up is the
// tri-quadratic B-spline over the stored values (lookup.h), and a B-spline
// does not pass through its coefficients: at a cell's centre it is a weighted
// mean of the 27 cells around it (one depth: (3/4)³ ≈ 0.42 on the cell
// itself). With the averages as coefficients the look-up is the averages
// blurred a second time. The classic cure for B-spline reconstruction is to
// choose the coefficients so that the spline passes through the samples it
// is given (the interpolation prefilter of B-spline signal processing:
// Unser, Aldroubi and Eden, 1991). Here the samples are the averages, each
// taken where on the surface it was measured: its leaf's surface centroid
// (bakeUvMapSet gives them from the bake's own rasterization). This needs no
// map, only the bake and its centroids: one equation per leaf.
//
// The iteration. Projected Richardson (Jacobi) sweeps from the averages a,
//     x_l ← clamp(x_l + a_l − L_l(x))       for every leaf l at once,
// where L_l(x) is the Smooth look-up at leaf l's centroid over the values x,
// with the look-up's own weights (SmoothStoredStencil, lookup.h: any depths,
// held values, empty cells), per channel in linear light (the decoded
// values), and clamp is the sample type's range (storableRange, channels.h).
// At one depth, away from empty cells, L is the B-spline's sampling matrix,
// whose eigenvalues lie in [1/8, 1] ((1/2 … 1)³ per axis), so every sweep
// shrinks the error at every frequency, the fine ones slowest: a few sweeps
// restore most of what the second blur took, and stopping there leaves the
// finest (noisiest) frequencies damped. Clamping inside the sweeps keeps the
// values each sweep builds on storable; beside a hard edge between saturated
// colours, where an exact interpolant would overshoot the range, the values
// settle at its end. Measured (DESIGN.md §7): 8 sweeps gain as much as 16 to
// 0.02 dB, and beat the regularised least-squares solve of the same
// equations (conjugate gradients, clamped at the end) on the charts
// (TextureTransformTest 32.5 against 31.5 dB).
//
// What stays. The tree's shape, its normal flags and its node values (held
// and mip values): a held value enters each look-up that reads it as a
// constant. A leaf whose centroid has no look-up (not finite, outside the
// cube) keeps its average.
//
// Against fitted values (uv_fit.h). The fit matches the maps themselves at a
// lattice of surface samples, so where a cell holds detail its average has
// lost it wins more on hard-edged charts (1 to 2 dB); but it needs the maps,
// costs about 20× the bake's time, and loses where its samples are too few
// (curved surfaces). Interpolated values keep exactly what the bake
// measured, and gained on every shared model (DESIGN.md §7).
//
// Cost. Memory, released on return: per leaf the held values' constant and
// where its terms are (24 bytes), its stencil's leaf weights (8 bytes each,
// 27 away from a change of depth and empty cells), and three value vectors
// in single precision (4 bytes per channel per leaf; the look-up sums in
// single precision too). Time: one stencil per leaf, then per sweep one pass
// over the stencils; the report's errors cost one pass more, so they are
// measured only when a report is asked for.
//
// Determinism: each sweep writes every leaf from its own centroid's stencil
// into a second vector, every sum runs in the stencil's order, so the result is the same bit for bit for any number of
// threads.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/octree.h"
#include "octex/status.h"

namespace octex {

struct InterpolateOptions {
    /// Richardson sweeps (0: the averages back, unchanged).
    int sweeps = 8;
};

struct InterpolateReport {
    uint64_t leaves = 0;
    uint64_t points = 0;     ///< leaves with a look-up at their centroid
    uint64_t unsampled = 0;  ///< leaves without one (they keep their values)
    uint64_t clamped = 0;    ///< channel values the last sweep clamped to the range
    /// The mean over the sampled leaves and channels of |L_l − a_l|, in the
    /// stored encoding scaled to [0,1] (DESIGN.md §12.1): with the averages,
    /// and with the values as stored.
    double errorBefore = 0.0, errorAfter = 0.0;
};

/// `tree` with its leaf values interpolated as above; centroids[l] is leaf l's
/// surface centroid in texture space (leaf order: Octree::leafValue's, as
/// bakeUvMapSet() gives them). InvalidArgument for another number of
/// centroids than leaves or sweeps outside 0..64; LimitExceeded for stencils
/// past OctreeLimits' memory.
Result<Octree> interpolateAverages(const Octree& tree, const std::vector<std::array<double, 3>>& centroids,
                                   const InterpolateOptions& options = {}, InterpolateReport* report = nullptr);

}  // namespace octex
