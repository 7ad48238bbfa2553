// Merging paint into a texture (paper §4.1 steps 2–5, §4.2; DESIGN.md §6).
//
// Paint is an octree in paintLayout(): four f32 channels of linear colour
// premultiplied by alpha, then alpha, where alpha is how much paint covers the
// cell (projectPaint(), paint_projection.h, makes one from a painted image;
// textureAsPaint() one from another texture, `oct-paint-merge --layer`).
// blendPaint() merges it into a texture in four steps, each cell blended once:
//  1. Boundary (step 3). Every empty cell beside a paint leaf, at that leaf's
//     depth, is marked (where marked cells nest, the finer stay), in a copy of
//     the paint that only step 2 reads: "its intensities don't matter, only
//     its effect on the next step".
//  2. The texture's resolution (step 4, §4.2 "fine detail over smooth low
//     resolution paint"). Every texture leaf inside which the paint or its
//     boundary has finer cells is refined with refineLeaves() (tree_edit.h):
//     its old value becomes the node's held value and its children the values
//     the look-up's refinement gives them, so look-ups do not move and the
//     texture around the paint is at the paint's resolution.
//  3. The paint's resolution (step 2, §4.2 "a wash over detail"). Every paint
//     leaf inside which the texture has finer leaves is refined the same way
//     (without the boundary: transparent cells off the surface would thin the
//     paint where the look-up finds no cell), so a coarse wash is blended into
//     each fine texture leaf with the paint's own smooth value there, and the
//     texture's detail is kept.
//  4. The merge (step 5). Every texture leaf with paint at its cell or above
//     it is blended with it (BlendMode, below); paint with alpha > 0 where the
//     texture has nothing makes a new leaf (Over, Add, Replace; see
//     kNewLeafAlpha); paint of alpha 0 changes nothing.
// The paint's (temporary) cells are then dropped (step 6): the result has the
// texture's layout, root cube and the larger of the two max depths. Culling
// (step 7) is the caller's: cullToSurface() with the surface (cull.h).
//
// Node values. A held value is a node's colour at its own level (DESIGN.md
// §2, §3): every one, those refinement made (a refined leaf's old value)
// included, is blended like a leaf with the paint over the surface below the
// node (the average of the paint at the texture's leaves under it, each by its
// volume, 0 where there is none), so look-ups across a change of depth inside
// the paint see the paint on both sides, and a node the paint does not reach
// keeps its value, so refinement alone changes no look-up. Normal flags are the texture's, ORed with the paint's where the paint
// made new leaves; a mip value stays on every node whose leaves did not
// change and is recomputed (nodeAverages(), mip.h) on the others, so a texture
// with mip values comes out with mip values where it had them.
//
// Values are blended in linear light (decodeValue(): sRGB decoded; a Data or
// Linear layout as stored) with straight colour: the paint's colour P is its
// premultiplied colour over its alpha, a its alpha times the opacity, and for
// each colour channel of the texture x (the texture's alpha A, when its layout
// has one):
//   Over      x' = a·P + (1 − a)·x            A' = a + (1 − a)·A
//   Multiply  x' = x·(1 − a + a·P)            A' = A
//   Add       x' = x + a·P                    A' = A
//   Replace   x' = P, where a > 0             A' = a
//   Erase     x unchanged                     A' = (1 − a)·A; without an alpha
//             channel the leaf is removed where a >= 1/2.
// A one-colour-channel texture takes the paint's luminance (Rec. 709
// weights); otherwise colour channel k takes the paint's channel k (k < 3).
// Results are encoded back with encodeValue() (integers rounded and clamped).
//
// Determinism: the result depends only on the arguments. Thread safety: no
// state; the trees passed in are only read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "octex/channels.h"
#include "octex/octree.h"
#include "octex/status.h"
#include "octex/triangle_cells.h"

namespace octex {

enum class BlendMode : uint8_t { Over, Multiply, Add, Replace, Erase };

/// "over", "multiply", "add", "replace", "erase".
const char* toString(BlendMode mode);
/// The inverse of toString(); InvalidArgument listing the modes otherwise.
Result<BlendMode> parseBlendMode(const std::string& name);

/// The layout of paint: four f32 channels, linear, premultiplied colour then
/// alpha (role Other, hasAlpha).
ChannelLayout paintLayout();

/// A new leaf (paint where the texture has no leaf) is made where the paint's
/// alpha times the opacity is above 0 for a texture with an alpha channel (it
/// takes that alpha), and at least this for one without (it is then opaque).
inline constexpr float kNewLeafAlpha = 0.5f;

struct BlendOptions {
    BlendMode mode = BlendMode::Over;
    double opacity = 1.0;  ///< 0..1: multiplies the paint's alpha
    OctreeLimits limits;   ///< on every tree built
    /// The surface (texture space), or nullptr. When given, the leaves the
    /// merge makes that no triangle meets are culled (cullToSurface(), the
    /// rule oct-cull uses; paper step 7): the texture's refined children
    /// before the merge, so that held values average the paint over the
    /// surface, and new leaves after it. The input's own leaves always stay.
    /// Without it, held values average over the input's leaves and the
    /// refined ones under paint.
    const std::vector<RasterTriangle>* surface = nullptr;
};

struct BlendReport {
    uint64_t paintLeaves = 0;     ///< leaves of the paint given
    uint64_t boundaryCells = 0;   ///< transparent cells added around it (step 1)
    uint64_t textureRefined = 0;  ///< texture leaves refined (step 2)
    uint64_t paintRefined = 0;    ///< paint leaves refined (step 3)
    uint64_t blended = 0;         ///< texture leaves blended with paint of alpha > 0
    uint64_t added = 0;           ///< new leaves where the texture had none
    uint64_t removed = 0;         ///< leaves erased (Erase without an alpha channel)
    uint64_t heldBlended = 0;     ///< held values blended with the paint over their node
    uint64_t culled = 0;          ///< leaves the merge made that no triangle of BlendOptions::surface meets
    uint64_t leavesBefore = 0, leavesAfter = 0;
    uint64_t mipValuesRecomputed = 0;
};

/// `paint` (paintLayout()) merged into `texture` by the steps above.
/// InvalidArgument when paint is not in paintLayout(), the root cubes differ,
/// the opacity is not in [0, 1], or the texture has no colour channel (a
/// one-channel alpha layout cannot be); LimitExceeded past options.limits.
/// `report`, when given, is filled in on success.
Result<Octree> blendPaint(const Octree& texture, const Octree& paint, const BlendOptions& options = {},
                          BlendReport* report = nullptr);

/// A texture as paint (`--layer`): every leaf and held value decoded to
/// linear (decodeValue()), premultiplied by its alpha (1 for a layout without
/// one), in paintLayout(); a one-colour-channel texture as grey; normal flags
/// kept; no mip values. LimitExceeded past `limits`.
Result<Octree> textureAsPaint(const Octree& layer, const OctreeLimits& limits = {});

}  // namespace octex
