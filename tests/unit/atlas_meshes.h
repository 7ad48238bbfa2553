// Generated meshes for the atlas tests (atlas_charts_test.cpp, atlas_param_test.cpp):
// a subdivided cube, a latitude-longitude sphere, a capped cylinder, a
// crumpled sheet, and a hostile triangle soup, with checks both tests share.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "octex/atlas_charts.h"
#include "octex/vec3.h"

namespace octex::atlas_test {

struct Mesh {
    std::vector<std::array<float, 3>> positions;
    std::vector<std::array<uint32_t, 3>> triangles;

    uint32_t add(double x, double y, double z) {
        positions.push_back({float(x), float(y), float(z)});
        return uint32_t(positions.size() - 1);
    }
};

constexpr double kPi = 3.14159265358979323846;

/// A unit cube [-1, 1]^3, each face an n x n grid of quads (two triangles
/// each), counter-clockwise seen from outside. `shared`: one vertex per
/// position; otherwise each face has its own vertices (duplicated on the edges,
/// as glTF cubes with face normals are).
inline Mesh cube(int n, bool shared) {
    Mesh m;
    std::vector<std::array<int, 3>> keys;
    std::vector<uint32_t> ids;
    auto vertex = [&](const std::array<int, 3>& key) {
        for (size_t i = 0; i < keys.size(); ++i)
            if (keys[i] == key) return ids[i];
        keys.push_back(key);
        ids.push_back(uint32_t(m.positions.size()));
        return m.add(2.0 * key[0] / n - 1.0, 2.0 * key[1] / n - 1.0, 2.0 * key[2] / n - 1.0);
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            if (!shared) {  // a face's own vertices
                keys.clear();
                ids.clear();
            }
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    auto corner = [&](int di, int dj) {
                        std::array<int, 3> key{};
                        key[size_t(axis)] = side * n;
                        key[size_t(a)] = i + di;
                        key[size_t(b)] = j + dj;
                        return vertex(key);
                    };
                    const uint32_t v00 = corner(0, 0), v10 = corner(1, 0), v01 = corner(0, 1), v11 = corner(1, 1);
                    // (a, b, axis) is right-handed: a x b = axis, so (a, b) order faces +axis.
                    if (side == 1) {
                        m.triangles.push_back({v00, v10, v11});
                        m.triangles.push_back({v00, v11, v01});
                    } else {
                        m.triangles.push_back({v00, v11, v10});
                        m.triangles.push_back({v00, v01, v11});
                    }
                }
        }
    return m;
}

/// A unit sphere of `stacks` x `slices`, triangles at the poles, the seam's
/// vertices duplicated (slice 0 and slice `slices` at the same positions), outward.
inline Mesh sphere(int stacks, int slices) {
    Mesh m;
    std::vector<std::vector<uint32_t>> ring(size_t(stacks + 1));
    for (int i = 0; i <= stacks; ++i) {
        const double theta = kPi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2.0 * kPi * j / slices;
            ring[size_t(i)].push_back(m.add(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                            std::cos(theta)));
        }
    }
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = ring[size_t(i)][size_t(j)], b = ring[size_t(i)][size_t(j + 1)];
            const uint32_t c = ring[size_t(i + 1)][size_t(j)], d = ring[size_t(i + 1)][size_t(j + 1)];
            if (i < stacks - 1) m.triangles.push_back({a, c, d});  // none at the south pole (c = d)
            if (i > 0) m.triangles.push_back({a, d, b});           // none at the north pole (a = b)
        }
    return m;
}

/// A cylinder of radius 1 along z in [0, height], `slices` around and `rows`
/// along, closed by two fans (centre vertices), outward.
inline Mesh cylinder(int slices, int rows, double height) {
    Mesh m;
    std::vector<std::vector<uint32_t>> ring(size_t(rows + 1));
    for (int i = 0; i <= rows; ++i)
        for (int j = 0; j < slices; ++j) {
            const double phi = 2.0 * kPi * j / slices;
            ring[size_t(i)].push_back(m.add(std::cos(phi), std::sin(phi), height * i / rows));
        }
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = ring[size_t(i)][size_t(j)], b = ring[size_t(i)][size_t((j + 1) % slices)];
            const uint32_t c = ring[size_t(i + 1)][size_t(j)], d = ring[size_t(i + 1)][size_t((j + 1) % slices)];
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    const uint32_t bottom = m.add(0.0, 0.0, 0.0), top = m.add(0.0, 0.0, height);
    for (int j = 0; j < slices; ++j) {
        const size_t k = size_t(j), l = size_t((j + 1) % slices);
        m.triangles.push_back({bottom, ring[0][l], ring[0][k]});
        m.triangles.push_back({top, ring[size_t(rows)][k], ring[size_t(rows)][l]});
    }
    return m;
}

/// An n x n grid over [0, 1]^2 with random heights of `amplitude`: a crumpled
/// sheet, whose normals swing far (LSCM's hard case).
inline Mesh crumpled(int n, double amplitude, uint32_t seed) {
    Mesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> h(-amplitude, amplitude);
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) m.add(double(i) / n, double(j) / n, h(rng));
    auto at = [&](int i, int j) { return uint32_t(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

/// The soup: a sphere whose every triangle has its own three vertices, plus
/// zero-area triangles (a repeated vertex, three collinear points, a sliver), a
/// T-junction (a strip beside the sphere whose one long edge meets two short
/// ones), a non-manifold fin (three triangles on one edge), a triangle wound
/// the other way, and one with a NaN corner. `degenerate` gets the indices of
/// the triangles with no area or a non-finite corner.
inline Mesh soup(std::vector<uint32_t>& degenerate) {
    const Mesh s = sphere(12, 24);
    Mesh m;
    for (const auto& t : s.triangles) {
        std::array<uint32_t, 3> tri{};
        for (size_t k = 0; k < 3; ++k) {
            const auto& p = s.positions[t[k]];
            tri[k] = m.add(p[0], p[1], p[2]);
        }
        m.triangles.push_back(tri);
    }
    // Zero area: a repeated vertex, then three collinear points, both on the sphere's vertices.
    degenerate.push_back(uint32_t(m.triangles.size()));
    m.triangles.push_back({m.triangles[0][0], m.triangles[0][1], m.triangles[0][1]});
    const uint32_t c0 = m.add(3.0, 0.0, 0.0), c1 = m.add(3.5, 0.0, 0.0), c2 = m.add(4.0, 0.0, 0.0);
    degenerate.push_back(uint32_t(m.triangles.size()));
    m.triangles.push_back({c0, c1, c2});
    // A sliver of area 5e-14, below minRelativeArea (1e-14) times the squared diagonal (about 60).
    const uint32_t s0 = m.add(5.0, 0.0, 0.0), s1 = m.add(6.0, 0.0, 0.0), s2 = m.add(5.5, 1e-13, 0.0);
    degenerate.push_back(uint32_t(m.triangles.size()));
    m.triangles.push_back({s0, s1, s2});
    // A T-junction: (q0, q2) is one edge below, (q0, mid) and (mid, q2) two above.
    const uint32_t q0 = m.add(3.0, 2.0, 0.0), q1 = m.add(4.0, 2.0, 0.0), q2 = m.add(4.0, 3.0, 0.0);
    const uint32_t mid = m.add(3.5, 2.5, 0.0), q3 = m.add(3.0, 3.0, 0.0);
    m.triangles.push_back({q0, q1, q2});
    m.triangles.push_back({q0, mid, q3});
    m.triangles.push_back({mid, q2, q3});
    // A fin: three triangles on the edge (f0, f1).
    const uint32_t f0 = m.add(3.0, -2.0, 0.0), f1 = m.add(4.0, -2.0, 0.0);
    const uint32_t f2 = m.add(3.5, -1.0, 0.0), f3 = m.add(3.5, -3.0, 0.0), f4 = m.add(3.5, -2.0, 1.0);
    m.triangles.push_back({f0, f1, f2});
    m.triangles.push_back({f1, f0, f3});
    m.triangles.push_back({f0, f1, f4});
    // Wound the other way: a copy of triangle 5 of the sphere, reversed, on new vertices.
    {
        const auto t = m.triangles[5];
        const uint32_t a = m.add(m.positions[t[0]][0], m.positions[t[0]][1], m.positions[t[0]][2]);
        const uint32_t b = m.add(m.positions[t[1]][0], m.positions[t[1]][1], m.positions[t[1]][2]);
        const uint32_t c = m.add(m.positions[t[2]][0], m.positions[t[2]][1], m.positions[t[2]][2]);
        m.triangles.push_back({a, c, b});
    }
    // A NaN corner.
    const uint32_t nanVertex = m.add(std::nan(""), 0.0, 0.0);
    degenerate.push_back(uint32_t(m.triangles.size()));
    m.triangles.push_back({nanVertex, c0, q0});
    return m;
}

/// The area-weighted mean unit normal of some triangles of a segmentation,
/// recomputed from the welded positions.
inline Vec3d meanNormalOf(const ChartSegmentation& seg, const std::vector<uint32_t>& triangles) {
    Vec3d sum{{0.0, 0.0, 0.0}};
    for (uint32_t t : triangles) {
        const auto& w = seg.weldedTriangles[t];
        const Vec3d n = cross(sub(seg.weldedPositions[w[1]], seg.weldedPositions[w[0]]),
                              sub(seg.weldedPositions[w[2]], seg.weldedPositions[w[0]]));
        for (size_t a = 0; a < 3; ++a) sum[a] += 0.5 * n[a];  // |n| / 2 = area, n / |n| = unit normal
    }
    const double len = length(sum);
    return {sum[0] / len, sum[1] / len, sum[2] / len};
}

}  // namespace octex::atlas_test
