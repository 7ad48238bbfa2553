// RenderScene: Embree 3 triangles, stratified primary rays in tiles of pixels, shading.
#include "octex/render.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "octex/vec3.h"
#include "render_scene_impl.h"

namespace octex {

namespace {

constexpr int kTile = 16;

// A well-mixed 64-bit hash (splitmix64's finaliser): the jitter of a sample.
uint64_t mix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
double unitFloat(uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

// A number in a message: %g, so 1e20 stays short.
std::string shortNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// What is wrong with a posed position, or nothing when rays can trace it.
const char* positionFault(const std::array<float, 3>& p) {
    for (const float c : p) {
        if (!std::isfinite(c)) return "is not finite";
        if (std::abs(double(c)) > kMaxRenderCoordinate) return "lies beyond the range float rays can trace";
    }
    return nullptr;
}

// A triangle's corners in double precision (exact).
std::array<Vec3d, 3> corners(const std::vector<std::array<float, 3>>& positions, const std::array<uint32_t, 3>& tri) {
    return {toDouble(positions[tri[0]]), toDouble(positions[tri[1]]), toDouble(positions[tri[2]])};
}

}  // namespace

double footprintWidth(double pixelWidth, int strata, double cosine, double restArea, double posedArea) {
    const double stretch = 1.0 / std::max(std::abs(cosine), kMinFootprintCosine);
    const double toRest = posedArea > 0.0 ? std::sqrt(restArea / posedArea) : 1.0;
    const double width = pixelWidth / double(std::max(strata, 1)) * stretch * toRest;
    return width >= 0.0 ? width : 0.0;  // NaN (a rest position that is not finite): a point look-up
}

RenderScene::RenderScene(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
RenderScene::RenderScene(RenderScene&&) noexcept = default;
RenderScene& RenderScene::operator=(RenderScene&&) noexcept = default;
RenderScene::~RenderScene() = default;

const Aabb& RenderScene::bounds() const { return m_impl->bounds; }
uint64_t RenderScene::triangleCount() const { return m_impl->triangles; }

Result<RenderScene> RenderScene::build(std::vector<RenderMesh> meshes) {
    auto impl = std::make_unique<Impl>();
    for (size_t m = 0; m < meshes.size(); ++m) {
        const RenderMesh& mesh = meshes[m];
        const std::string name = "mesh " + std::to_string(m);
        if (mesh.rest.size() != mesh.posed.size())
            return invalidArgument(name + ": " + std::to_string(mesh.rest.size()) + " rest positions for " +
                                   std::to_string(mesh.posed.size()) + " posed ones");
        for (size_t v = 0; v < mesh.posed.size(); ++v) {
            const auto& p = mesh.posed[v];
            if (const char* fault = positionFault(p))
                return invalidData(name + ": vertex " + std::to_string(v) + ": posed position (" + shortNumber(p[0]) +
                                   ", " + shortNumber(p[1]) + ", " + shortNumber(p[2]) + ") " + fault + " (at most " +
                                   shortNumber(kMaxRenderCoordinate) + " on each axis)");
            impl->bounds.extend({p[0], p[1], p[2]});
        }
        for (const auto& t : mesh.triangles)
            for (uint32_t i : t)
                if (i >= mesh.posed.size())
                    return invalidArgument(name + ": vertex index " + std::to_string(i) + " out of range");
        impl->triangles += mesh.triangles.size();
    }
    if (impl->triangles == 0) return invalidArgument("the model has no triangles");

    impl->device = rtcNewDevice(nullptr);
    if (!impl->device) return internalError("Embree: cannot create a device");
    impl->scene = rtcNewScene(impl->device);
    rtcSetSceneFlags(impl->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
    for (const RenderMesh& mesh : meshes) {
        RTCGeometry g = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices =
            static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), std::max<size_t>(mesh.posed.size(), 1)));
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(uint32_t), mesh.triangles.size()));
        if (!vertices || (!indices && !mesh.triangles.empty())) {
            rtcReleaseGeometry(g);
            return internalError("Embree: cannot allocate a geometry buffer");
        }
        for (size_t v = 0; v < mesh.posed.size(); ++v)
            for (int a = 0; a < 3; ++a) vertices[3 * v + size_t(a)] = mesh.posed[v][size_t(a)];
        for (size_t t = 0; t < mesh.triangles.size(); ++t)
            for (int a = 0; a < 3; ++a) indices[3 * t + size_t(a)] = mesh.triangles[t][size_t(a)];
        rtcCommitGeometry(g);
        rtcAttachGeometry(impl->scene, g);  // ids are 0, 1, ... in order
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(impl->scene);
    if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE) return internalError("Embree: the scene failed to build");
    impl->meshes = std::move(meshes);
    return RenderScene(std::move(impl));
}

Status RenderScene::checkCamera(const Camera& camera) const {
    OCTEX_RETURN_IF_ERROR(camera.validate());
    const Aabb& box = m_impl->bounds;
    const double size = length(box.extent());
    const double extent = rayOriginExtent(camera), spacing = extent * FLT_EPSILON;
    if (!(spacing > size && size > 0)) return Status::ok();
    const std::array<double, 3>& p = camera.position;
    const bool plane = extent > std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});  // ortho_height's doing
    return invalidArgument(std::string(plane ? "ortho_height" : "position") + ": rays start up to " +
                           shortNumber(extent) + " from the origin, where floats are up to " + shortNumber(spacing) +
                           " apart: more than the model's size " + shortNumber(size) +
                           " (bring the camera closer to the model, or the model nearer the origin)");
}

Result<std::vector<float>> RenderScene::render(const Camera& camera, const SurfaceShader& shader,
                                               const RenderOptions& options, RenderStats* stats) const {
    OCTEX_RETURN_IF_ERROR(checkCamera(camera));
    if (options.samplesPerPixel < 1 || options.samplesPerPixel > 1024)
        return invalidArgument("samples per pixel " + std::to_string(options.samplesPerPixel) + " is not 1..1024");
    const auto start = std::chrono::steady_clock::now();
    const int width = camera.width, height = camera.height, spp = options.samplesPerPixel;
    const int strata = int(std::ceil(std::sqrt(double(spp))));
    const int tilesX = (width + kTile - 1) / kTile, tilesY = (height + kTile - 1) / kTile;
    const CameraFrame frame(camera);
    std::vector<float> image(size_t(width) * size_t(height) * 4, 0.0f);
    struct TileResult {
        Status status;
        uint64_t hits = 0, noColour = 0, shadingNormals = 0;
    };
    std::vector<TileResult> tiles(size_t(tilesX) * size_t(tilesY));
    const Impl& s = *m_impl;

    const bool lambert = options.shading == Shading::Lambert;
    tbb::parallel_for(size_t(0), tiles.size(), [&](size_t tile) {
        TileResult& result = tiles[tile];
        std::unique_ptr<ShadingContext> context = shader.newContext();
        std::unique_ptr<NormalContext> normals =
            lambert && options.normals ? options.normals->newContext() : std::unique_ptr<NormalContext>();
        RTCIntersectContext rtc;
        rtcInitIntersectContext(&rtc);
        const int x0 = int(tile % size_t(tilesX)) * kTile, y0 = int(tile / size_t(tilesX)) * kTile;
        for (int y = y0; y < std::min(y0 + kTile, height); ++y) {
            for (int x = x0; x < std::min(x0 + kTile, width); ++x) {
                double sum[3] = {0.0, 0.0, 0.0};
                int hits = 0;
                for (int n = 0; n < spp; ++n) {
                    const uint64_t h = mix((uint64_t(y) * uint64_t(width) + uint64_t(x)) * 1024u + uint64_t(n));
                    const double sx = x + (double(n % strata) + unitFloat(h)) / strata;
                    const double sy = y + (double(n / strata) + unitFloat(mix(h))) / strata;
                    const Ray ray = frame.ray(sx, sy);
                    const RTCRayHit rh = traceRay(s.scene, rtc, ray);
                    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;

                    const RenderMesh& mesh = s.meshes[rh.hit.geomID];
                    const std::array<uint32_t, 3>& tri = mesh.triangles[rh.hit.primID];
                    SurfaceHit hit;
                    hit.mesh = rh.hit.geomID;
                    hit.triangle = rh.hit.primID;
                    hit.u = rh.hit.u;
                    hit.v = rh.hit.v;
                    const double w0 = 1.0 - double(hit.u) - double(hit.v);
                    for (int a = 0; a < 3; ++a)
                        hit.rest[size_t(a)] = w0 * mesh.rest[tri[0]][size_t(a)] +
                                              double(hit.u) * mesh.rest[tri[1]][size_t(a)] +
                                              double(hit.v) * mesh.rest[tri[2]][size_t(a)];
                    const Vec3d corner0 = toDouble(mesh.posed[tri[0]]);
                    const Vec3d ng =
                        cross(sub(toDouble(mesh.posed[tri[1]]), corner0), sub(toDouble(mesh.posed[tri[2]]), corner0));
                    const double len = length(ng);
                    const double facing = dot(ng, ray.direction);
                    const double sign = (facing > 0.0 ? -1.0 : 1.0) / (len > 0.0 ? len : 1.0);
                    for (int a = 0; a < 3; ++a) {
                        hit.normal[size_t(a)] = float(ng[size_t(a)] * sign);
                        hit.direction[size_t(a)] = float(ray.direction[size_t(a)]);
                    }
                    const Vec3d rest0 = toDouble(mesh.rest[tri[0]]);
                    const double restLen =
                        length(cross(sub(toDouble(mesh.rest[tri[1]]), rest0), sub(toDouble(mesh.rest[tri[2]]), rest0)));
                    const double pixelWidth = frame.pixelWidth(double(rh.ray.tfar));
                    hit.footprint = footprintWidth(pixelWidth, strata, len > 0.0 ? facing / len : 1.0, restLen, len);

                    float rgb[3];
                    Result<bool> coloured = context->shade(hit, rgb);
                    if (!coloured) {
                        result.status = coloured.status();
                        return;
                    }
                    if (!*coloured) {
                        for (int c = 0; c < 3; ++c) rgb[c] = kNoColour[size_t(c)];
                        ++result.noColour;
                    }
                    double light = 1.0;
                    std::optional<Vec3d> shadingNormal;
                    if (normals) {
                        Vec3d restNormal;
                        Result<bool> found = normals->normal(hit, restNormal);
                        if (!found) {
                            result.status = found.status();
                            return;
                        }
                        if (*found)
                            shadingNormal =
                                posedShadingNormal(corners(mesh.rest, tri), corners(mesh.posed, tri), restNormal);
                    }
                    if (shadingNormal) {
                        const double side = dot(*shadingNormal, toDouble(hit.normal)) < 0.0 ? -1.0 : 1.0;
                        light = std::max(0.0, -side * dot(*shadingNormal, ray.direction));
                        ++result.shadingNormals;
                    } else if (lambert) {
                        light = std::abs(double(hit.normal[0]) * ray.direction[0] +
                                         double(hit.normal[1]) * ray.direction[1] +
                                         double(hit.normal[2]) * ray.direction[2]);
                    }
                    for (int c = 0; c < 3; ++c) sum[c] += double(rgb[c]) * light;
                    ++hits;
                }
                float* px = &image[(size_t(y) * size_t(width) + size_t(x)) * 4];
                for (int c = 0; c < 3; ++c) px[c] = float(sum[c] / spp);  // premultiplied by coverage
                px[3] = float(double(hits) / spp);
                result.hits += uint64_t(hits);
            }
        }
    });

    RenderStats total;
    for (const TileResult& t : tiles) {
        if (!t.status) return t.status;
        total.hits += t.hits;
        total.noColour += t.noColour;
        total.shadingNormals += t.shadingNormals;
    }
    total.samples = uint64_t(width) * uint64_t(height) * uint64_t(spp);
    total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stats) *stats = total;
    return image;
}

}  // namespace octex
