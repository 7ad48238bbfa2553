// Surface points by area, shuffled and scanline orders.
#include "surface_points.h"

#include "octex/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace octex::bench {

namespace {

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 normalized(const Vec3& a) {
    const double l = std::sqrt(dot(a, a));
    return {a[0] / l, a[1] / l, a[2] / l};
}

}  // namespace

SurfacePoints SurfacePoints::permuted(const std::vector<uint32_t>& order) const {
    SurfacePoints out;
    out.xyz.reserve(order.size());
    out.uv.reserve(order.size());
    out.uvPerUnit.reserve(order.size());
    for (const uint32_t i : order) {
        out.xyz.push_back(xyz[i]);
        out.uv.push_back(uv[i]);
        out.uvPerUnit.push_back(uvPerUnit[i]);
    }
    return out;
}

SurfacePoints sampleSurface(const GltfScene& scene, size_t count, uint64_t seed) {
    // The primitives whose baseColor map has its UV set, with that set and transform.
    std::vector<const TriangleMesh*> meshes;
    std::vector<const std::vector<std::array<float, 2>>*> uvs;
    std::vector<const GltfTextureTransform*> transforms;
    for (const GltfPrimitive& prim : scene.primitives) {
        if (prim.material < 0 || size_t(prim.material) >= scene.materials.size()) continue;
        const GltfTextureRef* ref = scene.materials[size_t(prim.material)].map(GltfMapRole::BaseColor);
        if (!ref || size_t(ref->uvSet()) >= prim.uvSets.size()) continue;
        meshes.push_back(&prim.mesh);
        uvs.push_back(&prim.uvSets[size_t(ref->uvSet())]);
        transforms.push_back(ref->transform ? &*ref->transform : nullptr);
    }
    SurfacePoints out;
    const std::vector<SurfacePoint> samples = sampleSurfaces(meshes, count, seed);
    out.xyz.reserve(samples.size());
    out.uv.reserve(samples.size());
    out.uvPerUnit.reserve(samples.size());
    for (const SurfacePoint& s : samples) {
        const TriangleMesh& mesh = *meshes[s.mesh];
        const auto& tri = mesh.triangles[s.triangle];
        std::array<double, 2> uv{0, 0};
        std::array<std::array<double, 2>, 3> corner{};  // the UVs the map reads at the corners
        Vec3 pos[3];
        for (size_t v = 0; v < 3; ++v) {
            const auto& tc = (*uvs[s.mesh])[tri[v]];
            for (size_t a = 0; a < 2; ++a) uv[a] += s.weights[v] * tc[a];
            corner[v] = {double(tc[0]), double(tc[1])};
            if (transforms[s.mesh]) corner[v] = transforms[s.mesh]->apply(corner[v]);
            for (size_t a = 0; a < 3; ++a) pos[v][a] = double(mesh.positions[tri[v]][a]);
        }
        if (transforms[s.mesh]) uv = transforms[s.mesh]->apply(uv);
        const Vec3 e1{pos[1][0] - pos[0][0], pos[1][1] - pos[0][1], pos[1][2] - pos[0][2]};
        const Vec3 e2{pos[2][0] - pos[0][0], pos[2][1] - pos[0][1], pos[2][2] - pos[0][2]};
        const Vec3 n = cross(e1, e2);
        const double area = 0.5 * std::sqrt(dot(n, n));  // > 0: sampleSurfaces skips degenerate triangles
        const double uvArea = 0.5 * std::abs((corner[1][0] - corner[0][0]) * (corner[2][1] - corner[0][1]) -
                                             (corner[2][0] - corner[0][0]) * (corner[1][1] - corner[0][1]));
        out.xyz.push_back(s.position);
        out.uv.push_back({float(uv[0]), float(uv[1])});
        out.uvPerUnit.push_back(area > 0.0 ? float(std::sqrt(uvArea / area)) : 0.0f);
    }
    return out;
}

std::vector<uint32_t> shuffledOrder(size_t n, uint64_t seed) {
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::mt19937_64 rng(seed);
    // Fisher–Yates with our own index draw (std::shuffle's use of the engine is unspecified).
    for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[size_t(rng() % i)]);
    return order;
}

std::vector<uint32_t> scanlineOrder(const SurfacePoints& points, const std::array<double, 3>& view,
                                    const std::array<double, 3>& up, int resolution, bool nearestOnly) {
    const Vec3 forward = normalized(view);
    const Vec3 right = normalized(cross(forward, up));
    const Vec3 down = cross(forward, right);  // image rows grow downwards
    const size_t n = points.size();
    std::vector<double> col(n), row(n), depth(n);
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < n; ++i) {
        col[i] = dot(points.xyz[i], right);
        row[i] = dot(points.xyz[i], down);
        depth[i] = dot(points.xyz[i], forward);
        lo[0] = std::min(lo[0], col[i]), hi[0] = std::max(hi[0], col[i]);
        lo[1] = std::min(lo[1], row[i]), hi[1] = std::max(hi[1], row[i]);
    }
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
    const auto pixel = [&](double v, double origin) {
        return std::clamp(int64_t((v - origin) / extent * resolution), int64_t(0), int64_t(resolution - 1));
    };
    std::vector<int64_t> key(n);
    for (size_t i = 0; i < n; ++i) key[i] = pixel(row[i], lo[1]) * resolution + pixel(col[i], lo[0]);
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        return key[a] != key[b] ? key[a] < key[b] : depth[a] != depth[b] ? depth[a] < depth[b] : a < b;
    });
    if (nearestOnly)  // the first point of each pixel is its nearest
        order.erase(std::unique(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] == key[b]; }),
                    order.end());
    return order;
}

}  // namespace octex::bench
