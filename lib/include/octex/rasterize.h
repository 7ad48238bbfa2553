// Rasterizing a textured surface into the cells of an octree (DESIGN.md §4, §7).
//
// Every triangle goes into every cell at its depth that holds part of
// its area (cellHoldsPart, triangle_cells.h: triangleBoxOverlap on the cell
// box, then cellOwnsPart on the clipped part; candidates come from the
// triangle's bounding box, candidateCells). A cell's value is the area-weighted average, in
// linear light, of the colour over the parts of all triangles inside it, then
// encoded with encodeValue(); its normal flags are the OR of normalFlagFor()
// of the normals of the triangles in it (buildOctree ORs them upward).
//
// Integration. The clipped polygon of a triangle in a cell is fan-triangulated
// from its first vertex; each sub-triangle is split into n × n congruent
// triangles whose centroids are sampled with equal weights (the centroid rule:
// exact for colours linear over the surface, second order otherwise). n is
// `RasterOptions::samplesPerEdge`, raised where the triangle has UVs and
// `RasterOptions::uvSpacing` > 0 to ceil(longest UV edge of the sub-triangle /
// uvSpacing) so that every texel footprint gets samples, capped at
// `maxSamplesPerEdge`.
//
// Boundaries. Cells are half-open, as RootCube::cellAt finds them: a cell a
// triangle only touches along an edge or at a point gets nothing from it, and
// a triangle lying in a cell boundary plane goes to the cell above the plane
// only. So a face on the model's bounding box (which RootCube::around puts on
// a cell boundary) fills one layer of cells, not two.
//
// Several depths (RasterInput::triangleDepths). Each triangle is rasterized
// at its own depth, except in cells that a deeper triangle overlaps: those
// are nodes, and the triangle goes into their children instead, down to
// cells no deeper triangle overlaps. So where triangles of different depths
// meet, the finer depth wins, every leaf holds each triangle's part in it
// (no leaf lies inside another) and a cell's value is still the average of
// all the surface in it. Nodes beside the shallower leaves then get held
// values (holdValuesBesideLeaves(), tree_edit.h) so that look-ups across the
// change of depth see both sides' colours. With one depth for all
// triangles this is exactly the one-depth rasterization.
//
// Determinism. Triangles are processed in parallel (oneTBB); each
// (cell, triangle) pair yields one record computed by one task, and the records
// are sorted by (cell, triangle) and reduced in that order, so the result is
// the same bytes for any thread count or schedule.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/octree.h"
#include "octex/status.h"
#include "octex/triangle_cells.h"

namespace octex {

/// One point of the surface where the colour is asked for.
struct SurfaceSample {
    uint32_t triangle = 0;             ///< index into RasterInput::triangles
    std::array<double, 3> position{};  ///< texture space
    std::array<double, 3> bary{};      ///< barycentric w.r.t. the triangle's corners
    std::array<double, 2> uv{};        ///< interpolated corner UVs (0,0 when there are none)
};

/// Where the colour comes from (uv2oct: a texture sampler mapping the UV into
/// the 2D map). Called concurrently from several threads: must be thread-safe.
class ColorSource {
public:
    virtual ~ColorSource() = default;
    /// Writes the linear colour of each of the `count` samples (all of one
    /// triangle, `samples[i].triangle`) into out[4·i .. 4·i + channels); the
    /// channels past the layout's are ignored. With RasterInput::moreLayouts
    /// (T textures in all), sample i's colour for texture x goes to
    /// out[4·(T·i + x) ..].
    virtual void sample(const SurfaceSample* samples, size_t count, float* out) const = 0;
};

/// A ColorSource calling a function once per sample.
class FunctionColorSource : public ColorSource {
public:
    using Function = std::function<void(const SurfaceSample&, float* linearRgba)>;
    explicit FunctionColorSource(Function f) : m_f(std::move(f)) {}
    void sample(const SurfaceSample* samples, size_t count, float* out) const override {
        for (size_t i = 0; i < count; ++i) m_f(samples[i], out + 4 * i);
    }

private:
    Function m_f;
};

struct RasterInput {
    std::vector<RasterTriangle> triangles;
    /// Empty, or one entry per triangle: the UVs of its three corners.
    std::vector<std::array<std::array<double, 2>, 3>> cornerUvs;
    ChannelLayout layout;
    /// More textures from the same rasterization (rasterizeSurfaces): the
    /// layouts of textures 1, 2, … (the colour source gives each its colour).
    /// They have the cells and normal flags of texture 0; the conflict count
    /// looks at texture 0's colours.
    std::vector<ChannelLayout> moreLayouts;
    RootCube root;
    int depth = 8;  ///< the tree's depth, 1..kMaxDepth: every triangle's without triangleDepths
    /// Empty, or one entry per triangle: the depth it is rasterized at,
    /// 1..depth (local depths, uv_bake.h). See "Several depths" above.
    std::vector<uint8_t> triangleDepths;
    const ColorSource* color = nullptr;  ///< required
    /// Empty, or one entry per triangle: the surface it belongs to (uv2oct: its
    /// part and material), for the conflict count of RasterReport.
    std::vector<uint32_t> surfaces;
};

struct RasterOptions {
    int samplesPerEdge = 4;      ///< n of the centroid rule per fan sub-triangle (>= 1)
    double uvSpacing = 0.0;      ///< > 0: at most this UV distance between samples (e.g. 0.5 / map width)
    int maxSamplesPerEdge = 16;  ///< cap on n (>= samplesPerEdge): bounds the cost where a map is minified (tiling)
    /// Conflicts (RasterReport): colours of two surfaces in one cell further
    /// apart than this on some channel, in the stored encoding scaled to [0,1].
    double conflictTolerance = 1.0 / 255.0;
    /// Bounds the trees built (buildOctree) and, before them, the (cell,
    /// triangle) records the rasterizer keeps: LimitExceeded as soon as those
    /// would take more than maxMemoryBytes (counted twice, as they are copied
    /// together once), so a depth far too deep for the surface fails early
    /// instead of filling the machine.
    OctreeLimits limits;
    /// Called as triangles are done, from worker threads (so it must be
    /// thread-safe), with the triangles done so far and the total; may be empty.
    std::function<void(uint64_t done, uint64_t total)> progress;
};

struct RasterReport {
    uint64_t triangles = 0;          ///< triangles given
    uint64_t skippedDegenerate = 0;  ///< zero area (to rounding: |ab × ac| <= 1e-14 · longest edge²)
    uint64_t skippedNonFinite = 0;   ///< a NaN or infinite position or UV
    uint64_t cells = 0;              ///< leaves of the result
    uint64_t pairs = 0;              ///< (cell, triangle) overlaps found
    /// With RasterInput::surfaces, per surface number: the area of its
    /// triangles, and the part of it in cells it shares with surface facing
    /// the other way (the cell's normal flags hold both directions of an
    /// axis) or with another surface whose colour there differs by more than
    /// RasterOptions::conflictTolerance: where one cell must show two colours.
    /// In units of a cell face at input.depth (cell edge², whatever the depth of the cells).
    std::vector<double> surfaceArea, conflictArea;
};

/// Rasterizes the triangles into an octree of depth input.depth: every leaf
/// at its triangles' depth (input.depth without triangleDepths) or finer, as
/// "Several depths" says.
/// InvalidArgument for a bad layout, root cube, depth, sample counts, a missing
/// colour source or cornerUvs of the wrong size; LimitExceeded past
/// options.limits. `report`, when given, is filled in on success.
/// InvalidArgument too when input.moreLayouts is not empty.
Result<Octree> rasterizeSurface(const RasterInput& input, const RasterOptions& options, RasterReport* report = nullptr);

/// rasterizeSurface for 1 + input.moreLayouts.size() textures at once, one
/// tree per layout (input.layout's first): each the bytes rasterizeSurface
/// makes of a colour source giving that texture's colours alone. The work
/// is shared: one rasterization serves every texture. `centroids`, when
/// given, gets one point per leaf in the trees' leaf order
/// (Octree::leafValue's): the area-weighted centroid, in texture space, of
/// the surface in the leaf's cell (the centroid rule on each fan
/// sub-triangle, exact for a position; on a curved surface it lies within
/// the sagitta of the surface), inside the cell as RootCube::cellAt finds
/// it (where rounding puts it on a face just outside, moved the least step
/// toward the cell's centre that brings it in).
Result<std::vector<Octree>> rasterizeSurfaces(const RasterInput& input, const RasterOptions& options,
                                              RasterReport* report = nullptr,
                                              std::vector<std::array<double, 3>>* centroids = nullptr);

}  // namespace octex
