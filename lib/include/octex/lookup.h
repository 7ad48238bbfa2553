// Point look-ups of an octree texture (paper §3.4, DESIGN.md §3).
//
// The descent. A neighbourhood of N×N×N cells (N = 3, or 5 for Filter::Quartic)
// centred on the cell holding the point is carried from the root toward the
// point. Each step replaces it by the N×N×N cells one level down around the
// point. A child cell is
//  - the real child where its parent is a node (a leaf, a node, or empty where
//    the child is absent);
//  - otherwise (the parent is a leaf, a virtual cell or empty) a *virtual*
//    cell: the refinement of the parents around it, per axis 3/4 and 1/4
//    (the paper's rule; weights 27/64, 9/64, 3/64, 1/64 in 3D) for N = 3, and
//    10/16, 5/16, 1/16 for N = 5.
// A node contributes to a virtual cell its held value, or nothing (empty)
// when it has none. The descent stops at the first level where no cell of the
// neighbourhood is a node.
//
// The finish (measured, see tests/unit/lookup_invariants_test.cpp): those
// weights are the refinement rule of the uniform B-spline of degree 2 (N = 3)
// or 4 (N = 5) whose coefficients are the cells' values, and the N×N×N cells
// are exactly its support at the point. So octex finishes by evaluating that
// B-spline at the stopping level. The value then does not depend on where the
// descent stops: it is continuous across every change of resolution (C¹ in a
// full neighbourhood for N = 3), reproduces linear functions exactly at any
// mix of depths, and refining a leaf into the values the rule gives it (its
// value kept as the node's held value) changes no look-up. Finishing
// trilinearly over the 2×2×2 nearest cells, as the paper writes, depends on
// the stopping depth and jumps where it changes. Measured on generated
// textures, in 8-bit code values, across a change of depth at 1e-4 of a
// cell: the B-spline jumps by at most 0.003 (the slope times the step), a
// trilinear finish of the same stencils by up to 33 (mean 4.5) with random
// colours and 5 with smooth ones; linear functions come back to 5e-7 at a
// random mix of depths. Refining beside empty cells (where the refined
// children keep full coverage) changes look-ups by up to 4.8 code values with
// random colours, 0.5 with smooth ones.
//
// Empty cells. Every cell carries premultiplied colour and coverage: a leaf
// or a held value is (c, 1), an empty cell (0, 0), a virtual cell whatever the
// refinement gives. Colour and coverage are evaluated with the same weights
// and divided at the end, so values beside empty cells are continuous too.
// Where the coverage at the point is 0 the look-up has no colour: every
// channel is NaN. Points outside the root cube have no colour.
//
// Values are filtered in linear light (sRGB channels decoded first) and
// returned linear; toStoredSpace() re-encodes them for reports.
//
// Minification (paper §3.5, DESIGN.md §4). sample(p, width, filter, out)
// looks up the texture averaged over a footprint `width` texture-space units
// across. Its level is the continuous depth L = log2(root edge / width), where
// a cell's edge equals the width (clamped to 0 above the root). The value at
// an integer level l is found down the point's path:
//  - the first node at depth >= l that is valid for minification (it has a
//    mip value and the rule of mip.h allows it): its mip value, the
//    surface-weighted average of the leaves in its cube. A node that is not
//    valid is passed, so the look-up continues to its child holding the
//    point, and colours of a side facing away never mix in (paper Fig. 5);
//  - a leaf met below l (every node above it was passed): its value;
//  - the point look-up with `filter`, where the path ends in a leaf at depth
//    <= l (the texture is no finer there than the footprint) or in an empty
//    cell (nothing of the point's own to average).
// The result blends the values of floor(L) and floor(L) + 1 linearly in L,
// so it changes continuously with the width (no popping as a camera moves);
// where one of them has no colour the other is used. At L >= maxDepth, and
// for width 0, it is the point look-up, bit for bit. Within a level the value
// is the node's (a box over the aligned cube holding the point, not a cube
// centred on it): interpolating between neighbouring nodes would mix
// neighbouring surfaces, which is the bleeding normal flags exist to stop.
// A look-up at level l reads nodes down to depth l + 1 only (deeper where
// nodes are not valid), so from a .octr a wide look-up loads no deep tile.
//
// Coherence. A Sampler keeps the neighbourhood of every level of its last
// descent. The neighbourhood of a level depends only on the cell holding the
// point at that level, so the next look-up restarts from the deepest level
// whose cell it shares with the previous point: a renderer's rays, visiting
// neighbouring points in turn, mostly redo the last level or two. The answer
// is bit for bit the same as a descent from the root.
//
// Threads: a Sampler is used by one thread at a time; a TextureAccess may be
// shared by any number of Samplers on any threads.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/mip.h"
#include "octex/node_block.h"
#include "octex/status.h"

namespace octex {

class Octree;

/// How a point look-up reconstructs the texture.
enum class Filter : uint8_t {
    Nearest = 0,  ///< the leaf holding the point; NaN in an empty cell
    Smooth = 1,   ///< 3×3×3 descent, tri-quadratic B-spline (the default)
    Quartic = 2,  ///< 5×5×5 descent, tri-quartic B-spline
};

/// "nearest", "smooth", "quartic".
const char* toString(Filter f);

/// What a texture is: the layout of its values, its root cube and depth.
struct TextureInfo {
    ChannelLayout layout;
    RootCube root;
    int maxDepth = 1;
    /// Whether any node may have a held value; false lets a look-up skip
    /// looking for them (a texture straight from uv2oct has none).
    bool hasHeldValues = true;
    /// The depth of every leaf when all leaves are at one depth, else -1 (or
    /// unknown). With no held values either, a look-up descends only through
    /// the nodes holding the cells around the point (the same answer, bit for
    /// bit, at a fraction of the work); a leaf or node found at a depth that
    /// contradicts it is an InvalidData error.
    int leafDepth = -1;
    /// No leaf and no held value lies shallower than this depth (1..maxDepth),
    /// or 0 when unknown. Above it a look-up needs only the nodes holding the
    /// cells around the point at that depth, not a neighbourhood per level
    /// (the same answer, bit for bit); a leaf or a held value found above it
    /// is an InvalidData error.
    int colourDepth = 0;
};

/// The shallowest depth holding a leaf or a held value (TextureInfo::
/// colourDepth), or 0 when the root holds a held value or nothing has colour.
int colourDepthOf(const Octree& tree);

/// One reader's view of a texture's node blocks. Every block it returns stays
/// valid (pinned) until release() or destruction, since a Sampler's cached
/// neighbourhoods point into them; the Sampler calls release() (and forgets
/// its neighbourhoods) before a look-up once heldBlocks() exceeds
/// Sampler::kMaxHeldBlocks, so a session pins a bounded number of blocks.
class NodeSession {
public:
    virtual ~NodeSession() = default;
    /// The block holding the root (always valid, never counted as held).
    virtual const NodeBlock& top() = 0;
    /// The block whose root is link number `link` of a block's link depth.
    /// An error (e.g. a tile that fails its checksum) ends the look-up with it.
    virtual Result<const NodeBlock*> linked(uint32_t link) = 0;
    /// How many distinct blocks other than top() are pinned now.
    virtual size_t heldBlocks() const { return 0; }
    /// Lets go of the blocks held so far (no NodeBlock from linked() may be used).
    virtual void release() {}
};

/// A texture look-ups can read: shareable across threads.
class TextureAccess {
public:
    virtual ~TextureAccess() = default;
    virtual const TextureInfo& info() const = 0;
    /// A new session for one Sampler.
    virtual std::unique_ptr<NodeSession> newSession() const = 0;
};

/// An in-memory Octree as a TextureAccess (one block, no links). The tree
/// must outlive it and stay unchanged. Minification reads the mip values the
/// tree has, where minifiableNodes(tree, bleedTolerance) allows (mip.h); a
/// tree without mip values minifies nowhere (every wide look-up goes down to
/// the leaves), so callers that filter give it computeMipValues() first.
/// (A NodeBlock's mip bit means "valid for minification": the access keeps
/// its own copy of the node records when the rule clears some.)
class OctreeAccess final : public TextureAccess {
public:
    explicit OctreeAccess(const Octree& tree, double bleedTolerance = kDefaultBleedTolerance);
    const TextureInfo& info() const override { return m_info; }
    std::unique_ptr<NodeSession> newSession() const override;

private:
    TextureInfo m_info;
    std::vector<NodeHeader> m_nodes;  // the tree's records with the rule applied, or empty: the tree's own
    NodeBlock m_block;
};

/// The cells a look-up finished with: its stencil.
struct Stencil {
    int size = 0;                     ///< N: 3 or 5 (0 before the first look-up or for Nearest)
    int depth = 0;                    ///< the level where the descent stopped
    std::array<int64_t, 3> centre{};  ///< the cell holding the point at that depth
    std::array<double, 3> local{};    ///< the point inside that cell, each in [0, 1]
    /// Per cell, x fastest: the premultiplied linear channels and the coverage.
    std::vector<std::array<float, 4>> premultiplied;
    std::vector<float> coverage;
};

/// The Smooth stencil of a point on a texture whose leaves all lie at one
/// depth and whose nodes hold no values (a bake straight from bakeUvMaps):
/// the 3×3×3 cells around the cell holding the point at that depth, and each
/// one's B-spline weight. The Smooth look-up there is
/// Σ weights[n]·coverage[n]·value[n] / Σ weights[n]·coverage[n] over the
/// cells (coverage 1 for a leaf, 0 for an empty cell), which is linear in the
/// leaves' values: what fitted values (uv_fit.h) solve for.
struct SmoothStencil {
    std::array<int64_t, 3> centre{};  ///< the cell holding the point (closed at the cube's far faces)
    /// Per cell, x fastest, cell centre + (x − 1, y − 1, z − 1): the weights
    /// the look-up gives it (the same single-precision numbers as the look-up's
    /// finish), summing to 1 up to rounding.
    std::array<float, 27> weights{};
};

/// The stencil of point p (texture space) in `root` at `depth`, computed by
/// the look-up's own code: for a texture as described at SmoothStencil, its
/// centre and weights are those of the Smooth look-up at p (Sampler::
/// lastStencil()'s centre and local). False (out unchanged) when p is
/// outside the cube or not finite. Thread-safe (a pure function).
bool smoothStencilAt(const RootCube& root, int depth, const std::array<double, 3>& p, SmoothStencil& out);

/// One stored value of an in-memory tree and its weight in a look-up
/// (SmoothStoredStencil).
struct StoredWeight {
    /// A leaf's index in the tree's leaf values (Octree::leafValue(uint32_t),
    /// below leafCount()), or leafCount() + n for the held value of node n.
    uint32_t value = 0;
    double weight = 0.0;
};

/// The Smooth look-up of an in-memory tree of any depths, as a linear
/// combination of its stored values (leaf values and held values): what
/// fitted values (uv_fit.h) solve for on mixed-depth trees.
///
/// The look-up's coverage does not depend on the values (a leaf or held
/// value has coverage 1, an empty cell or a node without one 0, a virtual
/// cell the refinement of its parents'), so with the tree's shape fixed the
/// look-up at p is Σ_i φ_i x_i over the decoded stored values x_i. This runs
/// the look-up's own descent (the step tables of lib/src/lookup, so the
/// refinement weights of refinement.h, and the finish's stencilWeights) with
/// each cell carried symbolically: a sparse combination of stored values and
/// its coverage; a virtual cell is the refinement of its parents'
/// combinations. Applied to the stored values, the weights give
/// Sampler::sample(p, Filter::Smooth) within float rounding (the look-up sums
/// in single precision, this in double; tests/unit/stored_stencil_test.cpp).
///
/// It keeps the levels of its last descent, as the look-up does, so
/// neighbouring points in turn are cheap; the result for a point does not
/// depend on the points before it. One object per thread; the tree must
/// outlive it, unchanged.
class SmoothStoredStencil {
public:
    explicit SmoothStoredStencil(const Octree& tree);
    ~SmoothStoredStencil();
    SmoothStoredStencil(const SmoothStoredStencil&) = delete;
    SmoothStoredStencil& operator=(const SmoothStoredStencil&) = delete;

    /// The stored values the Smooth look-up at p (texture space) reads and
    /// their weights φ, sorted by value, each > 0, normalised to sum to 1 (the
    /// division by the coverage). False, with `out` empty, where the look-up
    /// has no colour (outside the cube, not finite, or coverage 0).
    bool stencil(const std::array<double, 3>& p, std::vector<StoredWeight>& out);

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Counts of the work done, for benchmarks and tests.
struct SamplerStats {
    uint64_t lookups = 0;
    uint64_t levelsComputed = 0;  ///< neighbourhood levels built
    uint64_t levelsReused = 0;    ///< levels taken from the previous look-up
};

/// Point look-ups with a neighbourhood cache (see the top of this file).
class Sampler {
public:
    /// A session holding more blocks than this is released before the next look-up.
    static constexpr size_t kMaxHeldBlocks = 256;

    explicit Sampler(const TextureAccess& texture);
    ~Sampler();
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;

    const TextureInfo& info() const;

    /// Looks up point p (texture space): writes layout.channels linear values
    /// to out, NaN in every channel where there is no colour. An error only
    /// when the texture's storage fails (a tile that cannot be loaded).
    Status sample(const std::array<double, 3>& p, Filter filter, float* out);

    /// Looks up point p averaged over a footprint `width` texture-space units
    /// across (see Minification at the top of this file); width 0 is
    /// sample(p, filter, out) bit for bit. InvalidArgument for a width that is
    /// negative or NaN.
    Status sample(const std::array<double, 3>& p, double width, Filter filter, float* out);

    /// The stencil of the last Smooth or Quartic look-up that had a neighbourhood.
    const Stencil& lastStencil() const;

    /// Forgets the cached neighbourhoods and lets go of the blocks held.
    void reset();

    const SamplerStats& stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Options of sampleBatch().
struct BatchOptions {
    /// Points per task: consecutive points share one Sampler, so they keep
    /// the benefit of coherent order.
    size_t pointsPerTask = 4096;
    /// Visit the points along a Morton curve of the texture's cells (a
    /// parallel sort) instead of in the order given: random points then
    /// share most of their descents, as a renderer's coherent rays do. The
    /// values are the same either way; leave it on unless the points already
    /// come in a coherent order.
    bool reorder = true;
    /// The footprint of every point (Sampler::sample with a width); 0: point look-ups.
    double width = 0.0;
};

/// Looks up `count` points (x y z each, consecutive) into out (channels
/// floats each, in the order of the points), in parallel on the oneTBB arena
/// of the caller. The values do not depend on the number of threads or on
/// `options`: each look-up is the same as Sampler::sample()'s.
Status sampleBatch(const TextureAccess& texture, const double* xyz, size_t count, Filter filter, float* out,
                   const BatchOptions& options = {});

/// Re-encodes linear values (as sample() returns them) into the layout's
/// colour space, without quantizing: sRGB colour channels get the sRGB
/// curve, others are left as they are. NaN stays NaN.
void toStoredSpace(const ChannelLayout& layout, float* values);

}  // namespace octex
