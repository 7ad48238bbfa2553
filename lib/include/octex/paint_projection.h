// Paint projected from an image onto the surface a camera sees (paper §4.1
// step 1, §6.4; DESIGN.md §6): the paint octree that blendPaint() (blend.h)
// merges into a texture.
//
// The scene is the posed model with its texture-space positions (RenderScene:
// `posed` what the camera sees, `rest` where the paint is stored), so paint
// put on a posed model lands at the rest position of the surface it was
// painted on.
//
// What gets paint. A point of the surface gets the image's paint at its image
// point (projectPoint()) when
//  - it lies inside the image and in front of a perspective camera;
//  - its triangle faces the camera there (the posed triangle's counter-
//    clockwise normal points toward the camera: back faces get none, even on
//    a double-sided material, whose other side is the same texture);
//  - the camera sees it. The rays through the four pixel centres around its
//    image point (RenderScene::firstHits, one ray per pixel) decide when they
//    can: seen when one of them hits its triangle first, or none hits
//    anything clearly nearer (by more than 8 pixel widths at its depth, so
//    the next triangle of the same surface seen at a slant is no occluder);
//    hidden when all of them hit something clearly nearer. Otherwise the ray
//    through its own image point decides (RenderScene::sees). So an occluder
//    narrower than a pixel between pixel centres may be missed, as the image
//    itself could not show it.
// There is no grazing-angle fade: a surface seen at any angle takes the paint
// as it was painted.
//
// The paint octree. Triangles are rasterized (rasterizeSurface(),
// rasterize.h) into the cells of the paint's own resolution: each triangle at
// the depth whose cell edge is nearest, in log scale, to the width of one
// pixel on it in texture space (the pixel's width at its corner nearest the
// camera, times sqrt(rest area / posed area)), clamped to
// 1..ProjectionOptions::maxDepth; samples lie at most a pixel apart in the
// image (the rasterizer's UV spacing, with the triangle's image points as its
// UVs), each reading the image bilinearly (a tent two pixels wide, so the
// samples' tents leave no pixel out), so a cell averages the paint over its
// footprint. A triangle across the camera's plane is sampled as finely as the
// rasterizer allows; one wholly behind it is skipped. A cell's value is the area average of the premultiplied
// paint (colour times alpha, then alpha; 0 where a point gets no paint) in
// paintLayout(). Only triangles whose image box holds a pixel of alpha > 0
// are rasterized, and cells of alpha 0 are dropped, unless keepUnpainted;
// nothing is rasterized when no pixel sees the model.
//
// Determinism: the same bytes whatever the thread count (the rasterizer's
// guarantee; the visibility tests are pure functions of the point).
#pragma once

#include <cstdint>
#include <functional>

#include "octex/camera.h"
#include "octex/cell.h"
#include "octex/octree.h"
#include "octex/render.h"
#include "octex/status.h"
#include "octex/texture_map.h"

namespace octex {

struct ProjectionOptions {
    int maxDepth = 10;           ///< the paint's deepest depth, 1..kMaxDepth (paper §6.4)
    bool keepUnpainted = false;  ///< keep every visible cell, painted or not (alpha 0)
    OctreeLimits limits;
    /// Called as triangles are done, from worker threads (so it must be
    /// thread-safe), with the triangles done so far and the total; may be empty.
    std::function<void(uint64_t done, uint64_t total)> progress;
};

struct ProjectionReport {
    uint64_t pixelsOnModel = 0;                 ///< pixels whose centre's ray hits the model
    uint64_t pixelsPainted = 0;                 ///< pixels of alpha > 0
    uint64_t triangles = 0;                     ///< triangles rasterized (facing the camera, under paint)
    uint64_t samples = 0;                       ///< surface points asked for paint
    uint64_t samplesSeen = 0;                   ///< of them, seen by the camera
    uint64_t exactRays = 0;                     ///< of them, decided by a ray of their own (RenderScene::sees)
    uint64_t cells = 0;                         ///< leaves of the paint octree
    int shallowestDepth = 0, deepestDepth = 0;  ///< of the triangles rasterized (0 when none)
};

/// The paint `image` (camera.width × camera.height texels, linear colour and
/// straight alpha, row 0 at the top of the picture, as readTextureMap() gives
/// them), seen by `camera` on `scene`, as a paint octree in `root` with max
/// depth options.maxDepth (by the rules above). InvalidArgument for a camera
/// the scene refuses (RenderScene::checkCamera), an image of another size or
/// a max depth outside 1..kMaxDepth; LimitExceeded past options.limits.
/// `report`, when given, is filled in on success.
Result<Octree> projectPaint(const RenderScene& scene, const Camera& camera, const TextureMap& image,
                            const RootCube& root, const ProjectionOptions& options = {},
                            ProjectionReport* report = nullptr);

}  // namespace octex
