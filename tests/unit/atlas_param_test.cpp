// Atlas parameterization (atlas_param.h): the cube's planar faces without
// stretch, the cylinder's developable side, the sphere's bounded stretch, no
// flipped triangle anywhere (a crumpled sheet, the soup), splits, the same UVs
// for any thread count, and FlightHelmet (when ../shared/assets has it).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "atlas_meshes.h"
#include "octex/atlas_charts.h"
#include "octex/atlas_param.h"
#include "octex/gltf_read.h"

namespace octex {
namespace {

using atlas_test::Mesh;

struct Atlas {
    ChartSegmentation seg;
    Parameterization param;
};

Atlas build(const Mesh& m, const ChartOptions& charts = {}, const ParamOptions& param = {}) {
    Atlas a;
    Result<ChartSegmentation> s = segmentCharts(m.positions, m.triangles, charts);
    EXPECT_TRUE(s.isOk()) << s.status().message();
    if (!s.isOk()) return a;
    a.seg = std::move(s).value();
    Result<Parameterization> p = parameterizeCharts(a.seg, param);
    EXPECT_TRUE(p.isOk()) << p.status().message();
    if (p.isOk()) a.param = std::move(p).value();
    return a;
}

// The stretch of a chart recomputed here: the UV triangles scaled to the
// surface area, Sander's L2 from the singular values.
double recomputedStretch(const ChartSegmentation& seg, const ChartUv& c) {
    double surface = 0.0, flat = 0.0;
    for (size_t i = 0; i < c.triangles.size(); ++i) {
        const auto& w = seg.weldedTriangles[c.triangles[i]];
        surface += triangleArea(seg.weldedPositions[w[0]], seg.weldedPositions[w[1]], seg.weldedPositions[w[2]]);
        flat += 0.5 * signedUvArea(c.uvs[c.corners[i][0]], c.uvs[c.corners[i][1]], c.uvs[c.corners[i][2]]);
    }
    double sum = 0.0;
    for (size_t i = 0; i < c.triangles.size(); ++i) {
        const auto& w = seg.weldedTriangles[c.triangles[i]];
        const std::array<Vec3d, 3> p{seg.weldedPositions[w[0]], seg.weldedPositions[w[1]], seg.weldedPositions[w[2]]};
        const auto s =
            uvToSurfaceSingularValues(p, {c.uvs[c.corners[i][0]], c.uvs[c.corners[i][1]], c.uvs[c.corners[i][2]]});
        sum += triangleArea(p[0], p[1], p[2]) * 0.5 * (s[0] * s[0] + s[1] * s[1]);
    }
    return std::sqrt(sum / surface) * std::sqrt(flat / surface);
}

// No flipped UV triangle; every non-degenerate triangle in exactly one chart;
// the corners name the triangle's welded vertices; UV area = surface area,
// u, v >= 0; the stretch as recomputed and within the bound. Returns the
// number of flipped triangles.
size_t expectValidAtlas(const Atlas& a, size_t triangleCount, double maxStretch) {
    size_t flipped = 0;
    std::vector<int> seen(triangleCount, 0);
    EXPECT_EQ(a.param.chartOf.size(), triangleCount);
    for (size_t c = 0; c < a.param.charts.size(); ++c) {
        const ChartUv& uv = a.param.charts[c];
        EXPECT_EQ(uv.corners.size(), uv.triangles.size());
        EXPECT_EQ(uv.uvs.size(), uv.vertices.size());
        double flat = 0.0;
        for (size_t i = 0; i < uv.triangles.size(); ++i) {
            const uint32_t t = uv.triangles[i];
            ++seen[t];
            EXPECT_EQ(a.param.chartOf[t], int32_t(c));
            for (size_t k = 0; k < 3; ++k) EXPECT_EQ(uv.vertices[uv.corners[i][k]], a.seg.weldedTriangles[t][k]);
            const double s = signedUvArea(uv.uvs[uv.corners[i][0]], uv.uvs[uv.corners[i][1]], uv.uvs[uv.corners[i][2]]);
            if (!(s > 0.0)) ++flipped;
            flat += 0.5 * s;
        }
        EXPECT_NEAR(flat, uv.area, 1e-9 * uv.area) << "chart " << c;
        for (const auto& q : uv.uvs) {
            EXPECT_GE(q[0], 0.0);
            EXPECT_GE(q[1], 0.0);
        }
        EXPECT_NEAR(uv.stretch, recomputedStretch(a.seg, uv), 1e-9 * uv.stretch) << "chart " << c;
        EXPECT_GE(uv.stretch, 1.0 - 1e-9);
        EXPECT_LE(uv.stretch, uv.triangles.size() == 1 ? 1.0 + 1e-9 : maxStretch) << "chart " << c;
    }
    EXPECT_EQ(flipped, 0u);
    for (size_t t = 0; t < triangleCount; ++t) EXPECT_EQ(seen[t], a.seg.chartOf[t] < 0 ? 0 : 1) << "triangle " << t;
    return flipped;
}

TEST(AtlasParam, SingularValuesOfKnownMaps) {
    const std::array<Vec3d, 3> p{{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}}};
    // The identity: 1, 1. UV stretched twice along u: the surface is half as long per unit of u.
    auto s = uvToSurfaceSingularValues(p, {{{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}});
    EXPECT_NEAR(s[0], 1.0, 1e-12);
    EXPECT_NEAR(s[1], 1.0, 1e-12);
    s = uvToSurfaceSingularValues(p, {{{0.0, 0.0}, {2.0, 0.0}, {0.0, 1.0}}});
    EXPECT_NEAR(s[0], 1.0, 1e-12);
    EXPECT_NEAR(s[1], 0.5, 1e-12);
    // A rotation and a mirror change nothing.
    s = uvToSurfaceSingularValues(p, {{{0.0, 0.0}, {0.0, 3.0}, {3.0, 0.0}}});
    EXPECT_NEAR(s[0], 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(s[1], 1.0 / 3.0, 1e-12);
    EXPECT_TRUE(std::isinf(uvToSurfaceSingularValues(p, {{{0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}}})[0]));
    EXPECT_GT(signedUvArea({0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}), 0.0);
    EXPECT_LT(signedUvArea({0.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}), 0.0);
}

TEST(AtlasParam, CubeFacesArePlanarWithoutStretch) {
    const Mesh m = atlas_test::cube(4, false);
    const Atlas a = build(m);
    ASSERT_EQ(a.param.charts.size(), 6u);
    EXPECT_EQ(a.param.planarCharts, 6u);
    EXPECT_EQ(a.param.splits, 0u);
    expectValidAtlas(a, m.triangles.size(), 1.0 + 1e-9);
    for (const ChartUv& c : a.param.charts) {
        EXPECT_EQ(c.projection, ChartProjection::Planar);
        EXPECT_NEAR(c.stretch, 1.0, 1e-9);
        EXPECT_NEAR(c.maxAnisotropy, 1.0, 1e-6);
        EXPECT_NEAR(c.extent[0], 2.0, 1e-6);  // a 2 x 2 face, axis-aligned
        EXPECT_NEAR(c.extent[1], 2.0, 1e-6);
    }
    EXPECT_NEAR(a.param.maxStretch, 1.0, 1e-9);
}

TEST(AtlasParam, CylinderSideIsDevelopable) {
    const Mesh m = atlas_test::cylinder(48, 12, 3.0);
    const Atlas a = build(m);
    expectValidAtlas(a, m.triangles.size(), ParamOptions{}.maxStretch);
    EXPECT_EQ(a.param.splits, 0u);
    size_t lscm = 0;
    for (const ChartUv& c : a.param.charts) {
        if (c.projection != ChartProjection::Lscm) continue;
        ++lscm;
        // A band of flat quads unrolls exactly: LSCM finds the isometry.
        EXPECT_NEAR(c.stretch, 1.0, 1e-6);
        EXPECT_NEAR(c.maxAnisotropy, 1.0, 1e-5);
        EXPECT_GE(std::max(c.extent[0], c.extent[1]), 3.0 - 1e-6);  // the height unrolled (perhaps turned)
    }
    EXPECT_GE(lscm, 3u);
    EXPECT_EQ(a.param.planarCharts, a.param.charts.size() - lscm);  // the caps
}

TEST(AtlasParam, SphereHasBoundedStretch) {
    const Mesh m = atlas_test::sphere(32, 64);
    for (double maxStretch : {1.5, 1.05, 1.01}) {
        SCOPED_TRACE(maxStretch);
        ParamOptions options;
        options.maxStretch = maxStretch;
        const Atlas a = build(m, {}, options);
        expectValidAtlas(a, m.triangles.size(), maxStretch);
        EXPECT_GT(a.param.lscmCharts, 0u);
        EXPECT_LE(a.param.maxStretch, maxStretch);
        EXPECT_EQ(a.param.charts.size(), a.seg.charts.size() + a.param.splits);
        if (maxStretch < 1.02) {
            EXPECT_GT(a.param.splits, 0u);  // a 75° cap stretches more than 1 %
        }
    }
}

TEST(AtlasParam, NoFlipsOnACrumpledSheet) {
    // Normals up to 89° from the mean, so charts are large and crumpled: where
    // LSCM flips, the rule must split until none does.
    ChartOptions charts;
    charts.maxNormalAngleDegrees = 89.0;
    charts.maxCompactness = 1e9;
    ParamOptions param;
    param.maxStretch = 1e6;
    uint64_t refused = 0;
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        const Mesh m = atlas_test::crumpled(24, 0.08, seed);
        const Atlas a = build(m, charts, param);
        EXPECT_EQ(expectValidAtlas(a, m.triangles.size(), param.maxStretch), 0u) << "seed " << seed;
        refused += a.param.refusedLscmFlips;
    }
    std::cout << "crumpled sheets: " << refused << " LSCM maps refused for flips\n";
}

// Whether two UV triangles' interiors meet by more than `tolerance`, by brute force
// (separating axes over the six edge normals).
bool uvInteriorsMeet(const std::array<std::array<double, 2>, 3>& a, const std::array<std::array<double, 2>, 3>& b,
                     double tolerance) {
    for (const auto& t : {a, b})
        for (size_t e = 0; e < 3; ++e) {
            const double nx = t[e][1] - t[(e + 1) % 3][1], ny = t[(e + 1) % 3][0] - t[e][0];
            const double len = std::hypot(nx, ny);
            double aLo = INFINITY, aHi = -INFINITY, bLo = INFINITY, bHi = -INFINITY;
            for (size_t k = 0; k < 3; ++k) {
                aLo = std::min(aLo, (nx * a[k][0] + ny * a[k][1]) / len);
                aHi = std::max(aHi, (nx * a[k][0] + ny * a[k][1]) / len);
                bLo = std::min(bLo, (nx * b[k][0] + ny * b[k][1]) / len);
                bHi = std::max(bHi, (nx * b[k][0] + ny * b[k][1]) / len);
            }
            if (aHi - bLo <= tolerance || bHi - aLo <= tolerance) return false;
        }
    return true;
}

// Pairs of triangles of one chart whose UVs overlap, over every pair.
size_t overlappingPairs(const ChartUv& c) {
    size_t pairs = 0;
    const double tolerance = 1e-7 * std::max(c.extent[0], c.extent[1]);
    const auto corners = [&](size_t i) {
        return std::array<std::array<double, 2>, 3>{c.uvs[c.corners[i][0]], c.uvs[c.corners[i][1]],
                                                    c.uvs[c.corners[i][2]]};
    };
    for (size_t i = 0; i < c.corners.size(); ++i)
        for (size_t j = i + 1; j < c.corners.size(); ++j) pairs += uvInteriorsMeet(corners(i), corners(j), tolerance);
    return pairs;
}

// A spiral ramp of 1.5 turns, radii 1 to 2, rising `pitch` a turn: nearly
// flat for a small pitch, so projected, and its projection overlaps itself
// after a turn without flipping.
Mesh spiralRamp(double pitch) {
    Mesh m;
    const int steps = 90;
    for (int i = 0; i <= steps; ++i) {
        const double turns = 1.5 * i / steps, angle = 2.0 * atlas_test::kPi * turns;
        for (const double r : {1.0, 2.0}) m.add(r * std::cos(angle), r * std::sin(angle), pitch * turns);
    }
    for (uint32_t i = 0; i < uint32_t(steps); ++i) {
        const uint32_t a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1;  // inner, inner next, outer next, outer
        m.triangles.push_back({a, c, b});
        m.triangles.push_back({a, d, c});
    }
    return m;
}

TEST(AtlasParam, FoldingChartsAreSplit) {
    ChartOptions charts;
    charts.maxCompactness = 1e9;  // the whole ramp one chart
    for (const double pitch : {0.3, 3.0}) {
        SCOPED_TRACE(pitch);
        const Mesh m = spiralRamp(pitch);
        const Atlas a = build(m, charts);
        ASSERT_EQ(a.seg.charts.size(), 1u);
        expectValidAtlas(a, m.triangles.size(), ParamOptions{}.maxStretch);
        size_t pairs = 0;
        for (const ChartUv& c : a.param.charts) pairs += overlappingPairs(c);
        EXPECT_EQ(pairs, 0u);
        std::cout << "spiral ramp, pitch " << pitch << ": " << a.param.charts.size() << " charts ("
                  << a.param.planarCharts << " planar), " << a.param.refusedOverlaps << " maps refused for overlaps, "
                  << a.param.splits << " splits\n";
        if (pitch < 1.0) {
            EXPECT_GE(a.param.refusedOverlaps, 1u);  // the projection of the whole ramp overlaps
            EXPECT_GE(a.param.splits, 1u);
        }
    }
    // The ramp does fold without flipping: its projection along z (its mean normal) as one chart.
    const Mesh m = spiralRamp(0.3);
    ChartUv projected;
    for (const auto& p : m.positions) projected.uvs.push_back({p[0] + 2.0, p[1] + 2.0});
    projected.corners = m.triangles;
    projected.extent = {4.0, 4.0};
    for (const auto& t : m.triangles)
        EXPECT_GT(signedUvArea(projected.uvs[t[0]], projected.uvs[t[1]], projected.uvs[t[2]]), 0.0);
    EXPECT_GT(overlappingPairs(projected), 0u);
}

TEST(AtlasParam, TriangleSoup) {
    std::vector<uint32_t> degenerate;
    const Mesh m = atlas_test::soup(degenerate);
    const Atlas a = build(m);
    expectValidAtlas(a, m.triangles.size(), ParamOptions{}.maxStretch);
    for (uint32_t t : degenerate) EXPECT_EQ(a.param.chartOf[t], -1);
}

TEST(AtlasParam, SameUvsForAnyThreadCount) {
    const Mesh m = atlas_test::sphere(24, 48);
    ParamOptions options;
    options.maxStretch = 1.02;
    const Atlas reference = build(m, {}, options);
    for (int threads : {1, 2, 4}) {
        tbb::task_arena arena(threads);
        Atlas again;
        arena.execute([&] { again = build(m, {}, options); });
        ASSERT_EQ(again.param.charts.size(), reference.param.charts.size());
        EXPECT_EQ(again.param.chartOf, reference.param.chartOf);
        for (size_t c = 0; c < reference.param.charts.size(); ++c) {
            EXPECT_EQ(again.param.charts[c].triangles, reference.param.charts[c].triangles);
            EXPECT_EQ(again.param.charts[c].uvs, reference.param.charts[c].uvs);  // the same bits
        }
    }
}

TEST(AtlasParam, BadArguments) {
    const Mesh m = atlas_test::cube(1, true);
    Result<ChartSegmentation> s = segmentCharts(m.positions, m.triangles);
    ASSERT_TRUE(s.isOk());
    ParamOptions o;
    o.maxStretch = 0.9;
    EXPECT_EQ(parameterizeCharts(*s, o).status().code(), Errc::InvalidArgument);
    o = {};
    o.planarAngleDegrees = 90.0;
    EXPECT_EQ(parameterizeCharts(*s, o).status().code(), Errc::InvalidArgument);
    ChartSegmentation broken = *s;
    broken.chartOf[0] = -1;  // chart 0 names a triangle that is not its own
    EXPECT_EQ(parameterizeCharts(broken).status().code(), Errc::Internal);
}

// FlightHelmet (94,722 triangles over 6 primitives), all primitives as one
// soup: the figures for the report, and no flipped UV triangle.
TEST(AtlasParam, FlightHelmet) {
    const std::string path = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/FlightHelmet/FlightHelmet.gltf";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    Mesh m;
    for (const GltfPrimitive& p : scene->primitives) {
        const uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), p.mesh.positions.begin(), p.mesh.positions.end());
        for (const auto& t : p.mesh.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    ASSERT_EQ(m.triangles.size(), 94722u);
    // The defaults, then a near-90° bound with a tight stretch (larger, more curved charts: the
    // flip and stretch splits at work on real data).
    for (const double angle : {ChartOptions{}.maxNormalAngleDegrees, 89.0}) {
        ChartOptions chartOptions;
        chartOptions.maxNormalAngleDegrees = angle;
        ParamOptions paramOptions;
        paramOptions.maxStretch = angle > 80.0 ? 1.1 : ParamOptions{}.maxStretch;
        SCOPED_TRACE(angle);
        const auto start = std::chrono::steady_clock::now();
        Result<ChartSegmentation> s = segmentCharts(m.positions, m.triangles, chartOptions);
        ASSERT_TRUE(s.isOk()) << s.status().message();
        const auto segmented = std::chrono::steady_clock::now();
        Result<Parameterization> p = parameterizeCharts(*s, paramOptions);
        ASSERT_TRUE(p.isOk()) << p.status().message();
        const auto done = std::chrono::steady_clock::now();
        const Atlas a{std::move(s).value(), std::move(p).value()};
        const size_t flipped = expectValidAtlas(a, m.triangles.size(), paramOptions.maxStretch);
        const double segmentSeconds = std::chrono::duration<double>(segmented - start).count();
        const double paramSeconds = std::chrono::duration<double>(done - segmented).count();
        std::cout << "FlightHelmet at " << angle << "°, max stretch " << paramOptions.maxStretch << ": "
                  << m.triangles.size() << " triangles, " << a.seg.degenerateTriangles << " degenerate, "
                  << a.seg.nonManifoldEdges << " non-manifold edges; " << a.seg.charts.size() << " charts grown ("
                  << a.seg.mergedCharts << " merged) in " << segmentSeconds << " s; " << a.param.charts.size()
                  << " charts (" << a.param.planarCharts << " planar, " << a.param.lscmCharts << " LSCM, "
                  << a.param.splits << " splits, " << a.param.refusedLscmFlips << " LSCM maps refused for flips, "
                  << a.param.refusedStretch << " maps refused for stretch, " << a.param.refusedOverlaps
                  << " for overlaps) in " << paramSeconds << " s; stretch max " << a.param.maxStretch << ", mean "
                  << a.param.meanStretch << "; flipped UV triangles: " << flipped << "\n";
        EXPECT_EQ(flipped, 0u);
    }
}

}  // namespace
}  // namespace octex
