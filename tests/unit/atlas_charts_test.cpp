// Atlas charts (atlas_charts.h): a cube's six faces, the angle bound and
// connectivity on a sphere and a cylinder, a hostile soup, welding, the
// same charts for any thread count, and bad arguments.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "atlas_meshes.h"
#include "octex/atlas_charts.h"

namespace octex {
namespace {

using atlas_test::Mesh;

ChartSegmentation segment(const Mesh& m, const ChartOptions& options = {}) {
    Result<ChartSegmentation> r = segmentCharts(m.positions, m.triangles, options);
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return r.isOk() ? std::move(r).value() : ChartSegmentation{};
}

// Every non-degenerate triangle in exactly one chart, chartOf agreeing, each
// chart edge-connected, within the angle bound of its recomputed mean normal.
void expectValidCharts(const ChartSegmentation& seg, size_t triangleCount, const std::set<uint32_t>& degenerate,
                       double maxAngle) {
    ASSERT_EQ(seg.chartOf.size(), triangleCount);
    std::vector<int> seen(triangleCount, 0);
    for (size_t c = 0; c < seg.charts.size(); ++c) {
        const Chart& chart = seg.charts[c];
        ASSERT_FALSE(chart.triangles.empty());
        for (uint32_t t : chart.triangles) {
            ASSERT_LT(t, triangleCount);
            ++seen[t];
            EXPECT_EQ(seg.chartOf[t], int32_t(c));
        }
        // The angle bound against the mean normal recomputed here.
        const Vec3d mean = atlas_test::meanNormalOf(seg, chart.triangles);
        for (uint32_t t : chart.triangles)
            EXPECT_LE(angleDegrees(seg.triangleNormals[t], mean), maxAngle + 1e-9)
                << "chart " << c << " triangle " << t;
        EXPECT_LE(chart.maxNormalAngleDegrees, maxAngle + 1e-9);
        // Connected through shared welded edges.
        std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> byEdge;
        for (uint32_t t : chart.triangles)
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t a = seg.weldedTriangles[t][k], b = seg.weldedTriangles[t][(k + 1) % 3];
                byEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
            }
        std::set<uint32_t> reached{chart.triangles[0]};
        std::vector<uint32_t> todo{chart.triangles[0]};
        while (!todo.empty()) {
            const uint32_t t = todo.back();
            todo.pop_back();
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t a = seg.weldedTriangles[t][k], b = seg.weldedTriangles[t][(k + 1) % 3];
                for (uint32_t u : byEdge[{std::min(a, b), std::max(a, b)}])
                    if (reached.insert(u).second) todo.push_back(u);
            }
        }
        EXPECT_EQ(reached.size(), chart.triangles.size()) << "chart " << c << " is not connected";
    }
    for (size_t t = 0; t < triangleCount; ++t) {
        if (degenerate.count(uint32_t(t))) {
            EXPECT_EQ(seen[t], 0) << "degenerate triangle " << t << " is in a chart";
            EXPECT_EQ(seg.chartOf[t], -1);
        } else {
            EXPECT_EQ(seen[t], 1) << "triangle " << t;
        }
    }
    EXPECT_EQ(seg.degenerateTriangles, degenerate.size());
}

TEST(AtlasCharts, CubeHasSixFlatCharts) {
    for (bool shared : {true, false}) {
        const Mesh m = atlas_test::cube(4, shared);
        const ChartSegmentation seg = segment(m);
        ASSERT_EQ(seg.charts.size(), 6u) << (shared ? "shared" : "per-face") << " vertices";
        expectValidCharts(seg, m.triangles.size(), {}, 1e-9);
        std::set<std::array<int, 3>> normals;
        for (const Chart& c : seg.charts) {
            EXPECT_EQ(c.triangles.size(), 32u);
            EXPECT_NEAR(c.area, 4.0, 1e-9);
            EXPECT_NEAR(c.perimeter, 8.0, 1e-9);
            EXPECT_EQ(c.maxNormalAngleDegrees, 0.0);
            normals.insert({int(std::lround(c.meanNormal[0])), int(std::lround(c.meanNormal[1])),
                            int(std::lround(c.meanNormal[2]))});
        }
        EXPECT_EQ(normals.size(), 6u);               // one per face direction
        EXPECT_EQ(seg.weldedPositions.size(), 98u);  // 5^3 - 3^3: the duplicates welded
        EXPECT_EQ(seg.nonManifoldEdges, 0u);
    }
}

TEST(AtlasCharts, WeldJoinsNearbyVerticesOnly) {
    // Each face's own vertices moved along x by (face - 2.5) * 2.4e-7: copies of one corner at
    // most 1.2e-6 apart, within the default tolerance (1e-6 of the diagonal 2 sqrt 3), not
    // within 1e-10 of it, where each face is its own piece: still 6 charts, of 25 vertices each.
    Mesh m = atlas_test::cube(4, false);
    ASSERT_EQ(m.positions.size(), 150u);
    for (size_t v = 0; v < m.positions.size(); ++v) m.positions[v][0] += float((double(v / 25) - 2.5) * 2.4e-7);
    EXPECT_EQ(segment(m).weldedPositions.size(), 98u);
    ChartOptions tight;
    tight.weldRelativeTolerance = 1e-10;
    const ChartSegmentation seg = segment(m, tight);
    EXPECT_EQ(seg.weldedPositions.size(), 150u);
    EXPECT_EQ(seg.charts.size(), 6u);
}

TEST(AtlasCharts, SphereChartsKeepTheAngleBound) {
    const Mesh m = atlas_test::sphere(32, 64);
    for (double angle : {30.0, 60.0, 85.0}) {
        ChartOptions options;
        options.maxNormalAngleDegrees = angle;
        const ChartSegmentation seg = segment(m, options);
        SCOPED_TRACE(angle);
        expectValidCharts(seg, m.triangles.size(), {}, angle);
        // A cap of half-angle `angle` holds 2 pi (1 - cos angle) of the 4 pi: at least that many charts.
        EXPECT_GE(double(seg.charts.size()), 2.0 / (1.0 - std::cos(angle * atlas_test::kPi / 180.0)));
        EXPECT_LE(seg.charts.size(), 200u);
    }
}

TEST(AtlasCharts, CylinderSidesAndCaps) {
    const Mesh m = atlas_test::cylinder(48, 12, 3.0);
    const ChartSegmentation seg = segment(m);
    expectValidCharts(seg, m.triangles.size(), {}, ChartOptions{}.maxNormalAngleDegrees);
    // The caps are flat: each one chart of 48 triangles.
    int caps = 0;
    for (const Chart& c : seg.charts)
        if (std::abs(c.meanNormal[2]) > 0.999999) {
            ++caps;
            EXPECT_EQ(c.triangles.size(), 48u);
            EXPECT_EQ(c.maxNormalAngleDegrees, 0.0);
        }
    EXPECT_EQ(caps, 2);
    EXPECT_GE(seg.charts.size(), 5u);  // the side needs 3 at least (360° / 150°)
}

TEST(AtlasCharts, CompactnessBoundsLongCharts) {
    // A flat strip 40 x 1: one chart without the bound, several with it.
    Mesh m;
    for (int i = 0; i <= 80; ++i) {
        m.add(i * 0.5, 0.0, 0.0);
        m.add(i * 0.5, 1.0, 0.0);
    }
    for (uint32_t i = 0; i < 80; ++i) {
        m.triangles.push_back({2 * i, 2 * i + 2, 2 * i + 3});
        m.triangles.push_back({2 * i, 2 * i + 3, 2 * i + 1});
    }
    ChartOptions loose;
    loose.maxCompactness = 1e9;
    EXPECT_EQ(segment(m, loose).charts.size(), 1u);
    ChartOptions bounded;
    bounded.maxCompactness = 6.0;
    const ChartSegmentation seg = segment(m, bounded);
    EXPECT_GE(seg.charts.size(), 3u);  // (2L + 2)^2 / (4 pi L) <= 6 holds for L up to 16.8
    expectValidCharts(seg, m.triangles.size(), {}, 1e-9);
    for (const Chart& c : seg.charts) EXPECT_LE(c.perimeter * c.perimeter / (4.0 * atlas_test::kPi * c.area), 6.0);
}

TEST(AtlasCharts, TriangleSoup) {
    std::vector<uint32_t> degenerate;
    const Mesh m = atlas_test::soup(degenerate);
    const ChartSegmentation seg = segment(m);
    expectValidCharts(seg, m.triangles.size(), {degenerate.begin(), degenerate.end()},
                      ChartOptions{}.maxNormalAngleDegrees);
    EXPECT_GE(seg.nonManifoldEdges, 2u);  // the fin and the reversed copy's edges
    // The reversed copy (just before the NaN triangle) is not in the chart of the triangle it covers.
    const size_t reversed = m.triangles.size() - 2;
    EXPECT_NE(seg.chartOf[reversed], seg.chartOf[5]);
    // The welded sphere is one closed surface: far fewer charts than triangles.
    EXPECT_LT(seg.charts.size(), 40u);
}

TEST(AtlasCharts, SameChartsForAnyThreadCountAndRun) {
    std::vector<uint32_t> degenerate;
    const Mesh m = atlas_test::soup(degenerate);
    const ChartSegmentation reference = segment(m);
    for (int threads : {1, 2, 4}) {
        tbb::task_arena arena(threads);
        ChartSegmentation again;
        arena.execute([&] { again = segment(m); });
        ASSERT_EQ(again.charts.size(), reference.charts.size());
        EXPECT_EQ(again.chartOf, reference.chartOf);
        for (size_t c = 0; c < reference.charts.size(); ++c) {
            EXPECT_EQ(again.charts[c].triangles, reference.charts[c].triangles);
            EXPECT_EQ(again.charts[c].meanNormal, reference.charts[c].meanNormal);
        }
    }
}

TEST(AtlasCharts, BadArguments) {
    Mesh m = atlas_test::cube(1, true);
    m.triangles.push_back({0, 1, uint32_t(m.positions.size())});
    Result<ChartSegmentation> r = segmentCharts(m.positions, m.triangles);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), Errc::InvalidArgument);
    EXPECT_NE(r.status().message().find("triangle 12"), std::string::npos) << r.status().message();
    m.triangles.pop_back();
    for (double angle : {0.0, 180.0, std::nan("")}) {
        ChartOptions o;
        o.maxNormalAngleDegrees = angle;
        EXPECT_EQ(segmentCharts(m.positions, m.triangles, o).status().code(), Errc::InvalidArgument);
    }
    ChartOptions o;
    o.maxCompactness = 0.5;
    EXPECT_EQ(segmentCharts(m.positions, m.triangles, o).status().code(), Errc::InvalidArgument);
    // No triangles: no charts, no error.
    Result<ChartSegmentation> empty = segmentCharts(m.positions, {});
    ASSERT_TRUE(empty.isOk());
    EXPECT_TRUE(empty->charts.empty());
}

}  // namespace
}  // namespace octex
