// projectPaint: the visible, painted triangles rasterized with the image as
// their colour source (paint_projection.h).
#include "octex/paint_projection.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <optional>
#include <vector>

#include "octex/blend.h"
#include "octex/rasterize.h"
#include "octex/tree_edit.h"
#include "octex/vec3.h"

namespace octex {

namespace {

// A triangle of the scene, as the rasterizer's triangle number finds it.
struct PaintTriangle {
    uint32_t mesh = 0, triangle = 0;
    std::array<Vec3d, 3> posed{};
    Vec3d normal{};  ///< (p1 − p0) × (p2 − p0): toward the front
};

// Whether the front of a triangle with normal `n` faces the camera at posed point p.
bool facesCamera(const Camera& camera, const CameraBasis& basis, const Vec3d& n, const Vec3d& p) {
    return camera.orthographic() ? dot(n, basis.forward) < 0.0 : dot(n, sub(p, camera.position)) < 0.0;
}

// The paint at surface points: the image through the camera where the camera sees them.
class ProjectionSource : public ColorSource {
public:
    ProjectionSource(const RenderScene& scene, const Camera& camera, const TextureMap& image,
                     const std::vector<PixelHit>& hits, const std::vector<PaintTriangle>& triangles)
        : m_scene(scene),
          m_camera(camera),
          m_frame(camera),
          m_image(image),
          m_hits(hits),
          m_triangles(triangles),
          m_slack(1e-6 * length(scene.bounds().extent())) {}

    void sample(const SurfaceSample* samples, size_t count, float* out) const override {
        uint64_t seen = 0, exact = 0;
        for (size_t i = 0; i < count; ++i) {
            float* rgba = out + 4 * i;
            std::fill(rgba, rgba + 4, 0.0f);
            const PaintTriangle& t = m_triangles[samples[i].triangle];
            const std::array<double, 3>& b = samples[i].bary;
            Vec3d p{};
            for (int a = 0; a < 3; ++a)
                p[size_t(a)] =
                    b[0] * t.posed[0][size_t(a)] + b[1] * t.posed[1][size_t(a)] + b[2] * t.posed[2][size_t(a)];
            if (!facesCamera(m_camera, m_frame.basis(), t.normal, p)) continue;
            const std::optional<ImagePoint> at = m_frame.project(p);
            if (!at || !(at->x >= 0.0 && at->x < m_camera.width && at->y >= 0.0 && at->y < m_camera.height)) continue;
            const Nearby around = nearby(*at, t);
            if (around == Nearby::Hidden) continue;
            if (around == Nearby::Unsure) {
                ++exact;
                if (!m_scene.sees(m_frame, *at, p, t.mesh, t.triangle)) continue;
            }
            ++seen;
            m_image.sampleBilinear(at->x / m_camera.width, at->y / m_camera.height, WrapMode::ClampToEdge,
                                   WrapMode::ClampToEdge, rgba);
            const float alpha = std::clamp(rgba[3], 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) rgba[c] *= alpha;
            rgba[3] = alpha;
        }
        m_samples.fetch_add(count, std::memory_order_relaxed);
        m_seen.fetch_add(seen, std::memory_order_relaxed);
        m_exact.fetch_add(exact, std::memory_order_relaxed);
    }

    uint64_t samples() const { return m_samples.load(); }
    uint64_t seen() const { return m_seen.load(); }
    uint64_t exact() const { return m_exact.load(); }

private:
    // What the pixel centres around image point `at` show: that the camera
    // sees it (one of the four hits its triangle first, or none hits anything
    // clearly nearer than it: by more than kNearerPixels pixel widths, so a
    // neighbouring triangle of the same surface seen at a slant is not taken
    // for an occluder), that it is hidden (all of them hit something clearly
    // nearer), or neither (then a ray of its own decides).
    enum class Nearby { Seen, Hidden, Unsure };
    Nearby nearby(const ImagePoint& at, const PaintTriangle& t) const {
        const int i0 = int(std::floor(at.x - 0.5)), j0 = int(std::floor(at.y - 0.5));
        const double nearer = at.depth - kNearerPixels * m_frame.pixelWidth(at.depth) - m_slack;
        int pixels = 0, occluded = 0;
        for (int j = j0; j <= j0 + 1; ++j)
            for (int i = i0; i <= i0 + 1; ++i) {
                if (i < 0 || j < 0 || i >= m_camera.width || j >= m_camera.height) continue;
                const PixelHit& h = m_hits[size_t(j) * size_t(m_camera.width) + size_t(i)];
                if (h.mesh == t.mesh && h.triangle == t.triangle) return Nearby::Seen;
                ++pixels;
                occluded += h.mesh != PixelHit::kNone && double(h.depth) < nearer ? 1 : 0;
            }
        return occluded == 0 ? Nearby::Seen : occluded == pixels ? Nearby::Hidden : Nearby::Unsure;
    }

    static constexpr double kNearerPixels = 8.0;

    const RenderScene& m_scene;
    const Camera& m_camera;
    const CameraFrame m_frame;
    const TextureMap& m_image;
    const std::vector<PixelHit>& m_hits;
    const std::vector<PaintTriangle>& m_triangles;
    const double m_slack;  ///< float rounding of the hits' depths, in scene units
    mutable std::atomic<uint64_t> m_samples{0}, m_seen{0}, m_exact{0};
};

// Pixels of alpha > 0 in any rectangle of the image, by a summed-area table.
class PaintedPixels {
public:
    explicit PaintedPixels(const TextureMap& image)
        : m_width(image.width), m_sums((size_t(image.width) + 1) * (size_t(image.height) + 1), 0) {
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                at(x + 1, y + 1) = at(x, y + 1) + at(x + 1, y) - at(x, y) + (image.texel(x, y)[3] > 0.0f ? 1 : 0);
    }
    /// Painted pixels with x0 <= x < x1, y0 <= y < y1 (within the image).
    uint64_t count(int x0, int y0, int x1, int y1) const { return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0); }

private:
    uint64_t& at(int x, int y) { return m_sums[size_t(y) * (size_t(m_width) + 1) + size_t(x)]; }
    uint64_t at(int x, int y) const { return m_sums[size_t(y) * (size_t(m_width) + 1) + size_t(x)]; }
    int m_width;
    std::vector<uint64_t> m_sums;
};

}  // namespace

Result<Octree> projectPaint(const RenderScene& scene, const Camera& camera, const TextureMap& image,
                            const RootCube& root, const ProjectionOptions& options, ProjectionReport* report) {
    OCTEX_RETURN_IF_ERROR(scene.checkCamera(camera));
    if (image.width != camera.width || image.height != camera.height)
        return invalidArgument("the paint is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                               " pixels, the camera's image " + std::to_string(camera.width) + "x" +
                               std::to_string(camera.height));
    if (options.maxDepth < 1 || options.maxDepth > kMaxDepth)
        return invalidArgument("paint depth " + std::to_string(options.maxDepth) + " is not 1.." +
                               std::to_string(kMaxDepth));
    ProjectionReport rep;
    OCTEX_ASSIGN_OR_RETURN(const std::vector<PixelHit> hits, scene.firstHits(camera));
    for (const PixelHit& h : hits) rep.pixelsOnModel += h.mesh != PixelHit::kNone ? 1 : 0;
    const PaintedPixels painted(image);
    rep.pixelsPainted = painted.count(0, 0, image.width, image.height);
    if (rep.pixelsOnModel == 0 || (rep.pixelsPainted == 0 && !options.keepUnpainted)) {  // no surface gets paint
        if (report != nullptr) *report = rep;
        return Octree(paintLayout(), root, options.maxDepth);
    }

    // The triangles to rasterize, their depths and their image points as UVs.
    const CameraFrame frame(camera);
    RasterInput input;
    input.layout = paintLayout();
    input.root = root;
    input.depth = options.maxDepth;
    std::vector<PaintTriangle> triangles;
    const std::vector<RenderMesh>& meshes = scene.meshes();
    for (uint32_t m = 0; m < meshes.size(); ++m) {
        const RenderMesh& mesh = meshes[m];
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            const std::array<uint32_t, 3>& v = mesh.triangles[t];
            PaintTriangle pt{
                m, t, {toDouble(mesh.posed[v[0]]), toDouble(mesh.posed[v[1]]), toDouble(mesh.posed[v[2]])}};
            const RasterTriangle rest{toDouble(mesh.rest[v[0]]), toDouble(mesh.rest[v[1]]), toDouble(mesh.rest[v[2]])};
            if (!isFinite(rest[0]) || !isFinite(rest[1]) || !isFinite(rest[2])) continue;
            pt.normal = cross(sub(pt.posed[1], pt.posed[0]), sub(pt.posed[2], pt.posed[0]));
            bool faces = false;
            int behind = 0;
            double nearest = HUGE_VAL, x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
            std::array<std::array<double, 2>, 3> uvs{};
            for (int c = 0; c < 3; ++c) {
                faces = faces || facesCamera(camera, frame.basis(), pt.normal, pt.posed[size_t(c)]);
                const std::optional<ImagePoint> at = frame.project(pt.posed[size_t(c)]);
                if (!at) {
                    ++behind;
                    continue;
                }
                uvs[size_t(c)] = {at->x, at->y};
                nearest = std::min(nearest, at->depth);
                x0 = std::min(x0, at->x), y0 = std::min(y0, at->y), x1 = std::max(x1, at->x), y1 = std::max(y1, at->y);
            }
            if (!faces || behind == 3) continue;
            if (behind > 0) {  // across the camera's plane: the whole image, the finest samples
                x0 = y0 = -HUGE_VAL, x1 = y1 = HUGE_VAL;
                uvs = {{{0.0, 0.0}, {double(camera.width), 0.0}, {0.0, double(camera.height)}}};
            }
            const int ix0 = int(std::clamp(std::floor(x0) - 1.0, 0.0, double(camera.width)));
            const int iy0 = int(std::clamp(std::floor(y0) - 1.0, 0.0, double(camera.height)));
            const int ix1 = int(std::clamp(std::ceil(x1) + 1.0, 0.0, double(camera.width)));
            const int iy1 = int(std::clamp(std::ceil(y1) + 1.0, 0.0, double(camera.height)));
            if (ix0 >= ix1 || iy0 >= iy1) continue;  // outside the image
            if (!options.keepUnpainted && painted.count(ix0, iy0, ix1, iy1) == 0) continue;

            const double posedArea = length(pt.normal);
            const double restArea = length(cross(sub(rest[1], rest[0]), sub(rest[2], rest[0])));
            const double pixel =
                frame.pixelWidth(std::max(nearest, 0.0)) * (posedArea > 0.0 ? std::sqrt(restArea / posedArea) : 1.0);
            const double depth = pixel > 0.0 ? std::round(std::log2(root.edge / pixel)) : double(options.maxDepth);
            input.triangleDepths.push_back(uint8_t(std::clamp(depth, 1.0, double(options.maxDepth))));
            input.triangles.push_back(rest);
            input.cornerUvs.push_back(uvs);
            triangles.push_back(pt);
        }
    }
    rep.triangles = triangles.size();
    if (triangles.empty()) {
        if (report != nullptr) *report = rep;
        return Octree(paintLayout(), root, options.maxDepth);
    }
    const auto [shallowest, deepest] = std::minmax_element(input.triangleDepths.begin(), input.triangleDepths.end());
    rep.shallowestDepth = *shallowest;
    rep.deepestDepth = *deepest;

    const ProjectionSource source(scene, camera, image, hits, triangles);
    input.color = &source;
    RasterOptions raster;
    raster.samplesPerEdge = 1;
    raster.uvSpacing = 1.0;  // pixels: the UVs are image points
    raster.maxSamplesPerEdge = 32;
    raster.limits = options.limits;
    raster.progress = options.progress;
    OCTEX_ASSIGN_OR_RETURN(Octree paint, rasterizeSurface(input, raster));
    rep.samples = source.samples();
    rep.samplesSeen = source.seen();
    rep.exactRays = source.exact();
    if (!options.keepUnpainted) {
        OCTEX_ASSIGN_OR_RETURN(paint, filterOctree(
                                          paint,
                                          [](const CellCoord&, const uint8_t* value) {
                                              float alpha;
                                              std::copy(value + 12, value + 16, reinterpret_cast<uint8_t*>(&alpha));
                                              return alpha > 0.0f;
                                          },
                                          options.limits));
    }
    rep.cells = paint.leafCount();
    if (report != nullptr) *report = rep;
    return paint;
}

}  // namespace octex
