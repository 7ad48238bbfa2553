// Points spread evenly over a surface: area-uniform random samples of triangle
// meshes, seeded and deterministic. oct-diff compares two textures at such
// points; the look-up benchmarks visit them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "octex/mesh.h"

namespace octex {

/// One point on a surface: which triangle of which mesh, where in it, and its position.
struct SurfacePoint {
    uint32_t mesh = 0;      ///< index into the meshes passed to sampleSurfaces()
    uint32_t triangle = 0;  ///< index into that mesh's triangles
    /// Barycentric weights of the triangle's three vertices (>= 0, summing to 1):
    /// interpolate any per-vertex attribute (a UV) with them.
    std::array<double, 3> weights{{1.0, 0.0, 0.0}};
    std::array<double, 3> position{{0.0, 0.0, 0.0}};  ///< sum of weights[v] * vertex v, in double
};

/// Points distributed uniformly by area over all triangles of some meshes
/// (taken together; triangles of zero or non-finite area are never picked), in
/// the order they are drawn. Each draw picks a triangle with probability
/// proportional to its area, then a uniform point in it (a uniform point of
/// the unit square folded onto the triangle). The random numbers come from a
/// std::mt19937_64 seeded with `seed`, turned into doubles without the
/// standard library's distributions, so the same meshes and seed give the same
/// sequence of points on every platform, however it is cut into next() calls.
class SurfaceSampler {
public:
    /// Precondition: every mesh is valid (validateMesh), no pointer is null, and
    /// the meshes outlive the sampler.
    SurfaceSampler(std::vector<const TriangleMesh*> meshes, uint64_t seed);

    /// Whether there is no triangle of positive area (next() then gives nothing).
    bool empty() const { return m_triangles.empty(); }
    /// The total area of the triangles points are drawn from.
    double area() const { return m_cumulative.empty() ? 0.0 : m_cumulative.back(); }

    /// Replaces `out` by the next `count` points of the sequence (none when empty()).
    void next(size_t count, std::vector<SurfacePoint>& out);

private:
    std::vector<const TriangleMesh*> m_meshes;
    std::vector<std::pair<uint32_t, uint32_t>> m_triangles;  ///< (mesh, triangle) of positive area
    std::vector<double> m_cumulative;                        ///< running sum of their areas
    std::mt19937_64 m_rng;
};

/// The first `count` points of SurfaceSampler(meshes, seed).
std::vector<SurfacePoint> sampleSurfaces(const std::vector<const TriangleMesh*>& meshes, size_t count, uint64_t seed);

/// The positions of sampleSurfaces({&mesh}, count, seed).
std::vector<std::array<double, 3>> sampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed);

}  // namespace octex
