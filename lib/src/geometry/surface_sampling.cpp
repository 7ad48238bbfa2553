// Area-uniform surface points (octex/surface_sampling.h).
#include "octex/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "octex/vec3.h"

namespace octex {
namespace {

double areaOf(const TriangleMesh& mesh, const std::array<uint32_t, 3>& tri) {
    return triangleArea(toDouble(mesh.positions[tri[0]]), toDouble(mesh.positions[tri[1]]),
                        toDouble(mesh.positions[tri[2]]));
}

// A uniform double in [0, 1) from the top 53 bits of one draw.
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

SurfaceSampler::SurfaceSampler(std::vector<const TriangleMesh*> meshes, uint64_t seed)
    : m_meshes(std::move(meshes)), m_rng(seed) {
    double total = 0.0;
    for (size_t m = 0; m < m_meshes.size(); ++m) {
        const TriangleMesh& mesh = *m_meshes[m];
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
            const double area = areaOf(mesh, mesh.triangles[t]);
            if (!(area > 0.0) || !std::isfinite(area)) continue;
            total += area;
            m_cumulative.push_back(total);
            m_triangles.emplace_back(uint32_t(m), uint32_t(t));
        }
    }
}

void SurfaceSampler::next(size_t count, std::vector<SurfacePoint>& out) {
    out.clear();
    if (empty()) return;
    out.reserve(count);
    const double total = area();
    for (size_t n = 0; n < count; ++n) {
        const double pick = unit(m_rng) * total;
        const size_t k =
            std::min(size_t(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), pick) - m_cumulative.begin()),
                     m_triangles.size() - 1);
        double r1 = unit(m_rng), r2 = unit(m_rng);
        if (r1 + r2 > 1.0) {
            r1 = 1.0 - r1;
            r2 = 1.0 - r2;
        }
        SurfacePoint s;
        s.mesh = m_triangles[k].first;
        s.triangle = m_triangles[k].second;
        s.weights = {1.0 - r1 - r2, r1, r2};
        const TriangleMesh& mesh = *m_meshes[s.mesh];
        const auto& tri = mesh.triangles[s.triangle];
        for (size_t v = 0; v < 3; ++v) {
            const auto& p = mesh.positions[tri[v]];
            for (size_t a = 0; a < 3; ++a) s.position[a] += s.weights[v] * double(p[a]);
        }
        out.push_back(s);
    }
}

std::vector<SurfacePoint> sampleSurfaces(const std::vector<const TriangleMesh*>& meshes, size_t count, uint64_t seed) {
    SurfaceSampler sampler(meshes, seed);
    std::vector<SurfacePoint> out;
    sampler.next(count, out);
    return out;
}

std::vector<std::array<double, 3>> sampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed) {
    const std::vector<SurfacePoint> samples = sampleSurfaces({&mesh}, count, seed);
    std::vector<std::array<double, 3>> positions;
    positions.reserve(samples.size());
    for (const SurfacePoint& s : samples) positions.push_back(s.position);
    return positions;
}

}  // namespace octex
