// Fitted values (`uv2oct --fit`, DESIGN.md §7): leaf (and held) values whose Smooth
// look-up best reproduces the maps over the surface, instead of each cell's
// average.
//
// Why. A baked leaf holds the area-weighted average of the map over its cell
// (uv_bake.h), and the Smooth look-up is the tri-quadratic B-spline over those
// values (lookup.h): a B-spline whose coefficients are local averages is
// softer than the map, so hard edges blur. The fit chooses the coefficients
// instead.
//
// The objective. Surface samples s (a lattice of centroids over each
// triangle, about `samplesPerCell` per cell² of surface, each weighted by its
// share of the triangle's area in cell² units, α_s) each carry the colour g_s
// of the map over the sample's own piece of the triangle: the bake's material
// and map sampling (bakeUvMaps') at the centroids of that piece split k × k,
// k enough that they lie at most a texel of the finest map apart (at most 8).
// Where a texel spans the piece that is the map at the centroid; where the map
// is finer than the lattice (a tiled map under the size budget) it is what the
// map looks like at the lattice's spacing, as a cell average is, where point
// samples would alias its detail into the values. Each sample sees the 27
// cells of its Smooth stencil with the look-up's own weights
// (smoothStencilAt, lookup.h). Coverage is fixed: a leaf has coverage 1, an
// empty cell 0, so the look-up at s is Σ φ_si v_i with φ_si the weights of the
// present leaves normalised to sum 1, linear in the values v. Per channel the
// fit minimises
//     Σ_s α_s w_s (Σ_i φ_si v_i − g_s)² + λ Σ_i (v_i − a_i)²
// over the linear-light values v_i, with a_i the bake's average. w_s weighs
// the residual as the stored encoding sees it: on an sRGB colour channel the
// square of the sRGB curve's slope at the look-up there (first of the
// averages, then of the first solve's values: `steps` solves in all, each
// reweighted at the last one's look-up), so the fit minimises, to first order,
// the error in the 8-bit code values of the colour a small patch of surface
// shows (a pixel is the linear mean of its samples, encoded); 1 on alpha, on
// linear layouts, and with `encodedError` off. The weight is the slope where
// the look-up is, not where the sample's own colour is: a cell that cannot
// show its map's detail (a tiled map under the size budget, text finer than
// the cells) is then fitted to its mean, where weighing each sample by the
// slope at its own colour (12.92 near black, 0.42 at white) let its dark
// samples pull it darker than the mean a render shows (SheenCloth lost 2.6
// dB; DESIGN.md §7). (Unweighted, the fit spends its freedom
// on the bright side of an edge, where linear error is large but invisible,
// and rings on the dark side.) The regularisation keeps a leaf that few samples see (a corner the surface
// grazes) at its average instead of letting it swing to whatever its
// neighbours want, and damps the overshoot a least-squares spline makes
// beside a hard edge.
//
// The solver. Each solve's normal equations (AᵀWA + λI) v = AᵀWg + λa are assembled row
// by row (a leaf's row has the leaves within two cells of it) and solved by
// conjugate gradients (Eigen's, Jacobi preconditioner), started from the
// last solve's values (the averages, first), to a relative residual of `tolerance` or
// `maxIterations`. With the weights, each sRGB channel has its own matrix
// (one shared otherwise). The
// values are clamped to the sample type's range ([0, 1] for integers, ±65504
// for f16) and encoded with encodeValue(). The leaves, the tree's shape and
// its normal flags do not change.
//
// The tree. A one-depth bake straight from bakeUvMaps (every leaf at the
// input's depth, no held values) takes the path above: each sample sees the
// 27 leaves of smoothStencilAt. Any other tree of the input (local depths,
// whose nodes beside shallower leaves hold values; --adaptive's output) is
// fitted with the look-up's own stencil at each sample (SmoothStoredStencil,
// lookup.h): the descent carried symbolically, so a sample near a change of
// depth sees the leaves and held values its virtual cells refine from, with
// the weights the look-up gives them. The unknowns are then every leaf value
// and every held value: a held value is read by the look-up only (the
// virtual cells beside a change of depth refine from it), so it is a B-spline
// coefficient like a leaf's, and holding it at its average would leave the
// coarse side of every change of depth as soft as before; λ keeps one that
// few samples see near its average. Samples are spaced, and α measured, in
// cells of the depth their triangle was baked at (triangleDepths()), so λ
// weighs the same against a leaf of any depth. The rows of the normal
// equations are gathered from the samples that see each unknown, in sample
// order. InvalidArgument for a tree of another layout or root cube, or
// shallower than the input's depth.
//
// Cost. Memory, released on return: the leaves' neighbour table (112 bytes
// per leaf), the samples (152 bytes each, about samplesPerCell per leaf), the
// normal matrices (12 bytes per entry, up to 125 per row, about 60 on a
// surface; one per channel with the weights, each entry's value 8 bytes more
// per further channel) built from per-chunk rows (so about twice that while
// they are built), and a few vectors per channel: the peak was measured at
// about 1.3 kB per leaf over the bake's with one matrix (TextureTransformTest,
// 157 k leaves: 154 → 355 MB), not yet with three. Time: DESIGN.md §7.
// Mixed depths: the samples (48 bytes each), their stencils (8 bytes per
// weight, 27 or more per sample), the inverted index (8 bytes per weight), a
// dense row per thread (8 bytes per unknown per matrix) and the normal
// matrices: measured on the sample asset (1.08 M leaves, three matrices) at
// 3.2–3.4 GB peak against 0.34 GB for the bake, about 2.8 kB per leaf.
//
// Determinism: the result depends only on the tree, the input and the
// options, bit for bit, for any thread count: parallel work writes fixed
// slots, every sum runs in a fixed order, and each channel's solve is serial.
#pragma once

#include <array>
#include <cstdint>

#include "octex/octree.h"
#include "octex/status.h"
#include "octex/uv_bake.h"

namespace octex {

struct FitOptions {
    /// λ, relative to the weight of a cell crossed by one cell² of surface.
    double lambda = 0.02;
    /// Minimise the error in the stored encoding rather than in linear light:
    /// on an sRGB layout each colour channel's residual is weighted by the
    /// square of the sRGB curve's slope at the sample's colour (so a dark
    /// sample counts as much as its 8-bit code values do). Alpha and linear
    /// layouts are unweighted.
    bool encodedError = true;
    /// Solves with encodedError, each weighted at the last one's look-up
    /// (the averages', first; see above). Without encodedError the weights
    /// do not change, so one is made whatever this says.
    int steps = 2;
    /// Samples per cell² of surface (each triangle gets at least one). Four
    /// is too few on a curved surface: the fit then matches its samples and
    /// misses between them (WaterBottle at depth 8: −0.6 dB against the
    /// averages with 4, +0.6 with 9, +0.7 with 16; DESIGN.md §7), but the
    /// fit's memory grows with the samples.
    double samplesPerCell = 4.0;
    /// Conjugate-gradient stop: relative residual ‖r‖ / ‖b‖ per channel.
    double tolerance = 1e-5;
    int maxIterations = 200;
};

struct FitReport {
    uint64_t leaves = 0;
    uint64_t heldValues = 0;  ///< held values fitted (mixed-depth trees only)
    uint64_t samples = 0;     ///< surface samples used
    uint64_t droppedSamples =
        0;                  ///< samples whose own cell is not a leaf (on a cell face the bake gave the other side)
    int iterations = 0;     ///< the most any channel took
    double residual = 0.0;  ///< the largest relative residual at the end
    uint64_t clamped = 0;   ///< channel values clamped to the sample type's range
    /// The error at the samples, Σ α e² / Σ α summed over the channels, e the
    /// look-up's error against the sample's colour in the stored encoding
    /// (srgb(look-up) − srgb(g) on an sRGB channel with encodedError; in
    /// linear light otherwise): with the averages, and with the fitted values
    /// as stored (after clamping and encoding).
    double errorBefore = 0.0, errorAfter = 0.0;
};

/// `baked` with its leaf values fitted to `input`'s maps (see the top of this
/// file); `baked` must be bakeUvMaps(input)'s result (same layout, cube and
/// depths). InvalidArgument for an input that does not match it, or bad
/// options; the errors of bakeTriangles' checks (uv_bake.h's) otherwise.
Result<Octree> fitUvMaps(const Octree& baked, const BakeInput& input, const FitOptions& options = {},
                         FitReport* report = nullptr);

}  // namespace octex
