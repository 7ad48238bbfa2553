// Atlas packing (atlas_pack.h), checked against a brute force of its own:
// every chart's triangles rasterized again at their packed texel positions
// (an exact triangle-square test), dilated by the padding, never sharing a
// texel with another chart's and never leaving the map; texel positions a
// rotation and uniform scale of the UVs, seen unmirrored; the density and size
// searches' results fit and the next step does not; the same packing for any
// thread count; the errors; FlightHelmet's utilization (when ../shared/assets has it).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "atlas_meshes.h"
#include "octex/atlas_charts.h"
#include "octex/atlas_pack.h"
#include "octex/atlas_param.h"
#include "octex/gltf_read.h"

namespace octex {
namespace {

using atlas_test::Mesh;
using Point = std::array<double, 2>;

Parameterization parameterize(const Mesh& m, const ParamOptions& options = {}) {
    Result<ChartSegmentation> s = segmentCharts(m.positions, m.triangles);
    EXPECT_TRUE(s.isOk()) << s.status().message();
    if (!s.isOk()) return {};
    Result<Parameterization> p = parameterizeCharts(*s, options);
    EXPECT_TRUE(p.isOk()) << p.status().message();
    return p.isOk() ? std::move(p).value() : Parameterization{};
}

Packing pack(const Parameterization& param, const PackOptions& options) {
    Result<Packing> p = packCharts(param, options);
    EXPECT_TRUE(p.isOk()) << p.status().message();
    return p.isOk() ? std::move(p).value() : Packing{};
}

// Closed square [i, i + 1] x [j, j + 1] and triangle: no separating axis
// among x, y and the triangle's edge normals (touching counts).
bool squareMeetsTriangle(int64_t i, int64_t j, const std::array<Point, 3>& t) {
    const std::array<Point, 4> square{{{double(i), double(j)},
                                       {double(i + 1), double(j)},
                                       {double(i), double(j + 1)},
                                       {double(i + 1), double(j + 1)}}};
    std::vector<Point> axes{{1.0, 0.0}, {0.0, 1.0}};
    for (size_t e = 0; e < 3; ++e) axes.push_back({t[(e + 1) % 3][1] - t[e][1], t[e][0] - t[(e + 1) % 3][0]});
    for (const Point& n : axes) {
        double tLo = INFINITY, tHi = -INFINITY, sLo = INFINITY, sHi = -INFINITY;
        for (const Point& p : t) {
            tLo = std::min(tLo, n[0] * p[0] + n[1] * p[1]);
            tHi = std::max(tHi, n[0] * p[0] + n[1] * p[1]);
        }
        for (const Point& p : square) {
            sLo = std::min(sLo, n[0] * p[0] + n[1] * p[1]);
            sHi = std::max(sHi, n[0] * p[0] + n[1] * p[1]);
        }
        if (tHi < sLo || sHi < tLo) return false;
    }
    return true;
}

// The properties of atlas_pack.h, by brute force. Returns the footprint
// texels counted here.
uint64_t expectValidPacking(const Parameterization& param, const Packing& packing, uint32_t padding) {
    EXPECT_EQ(packing.charts.size(), param.charts.size());
    if (packing.charts.size() != param.charts.size() || packing.size == 0) return 0;
    const int64_t size = packing.size;
    std::vector<std::vector<int32_t>> owner(packing.mapCount, std::vector<int32_t>(size_t(size * size), -1));
    uint64_t total = 0, overlaps = 0, outside = 0;
    for (size_t c = 0; c < param.charts.size(); ++c) {
        const ChartUv& chart = param.charts[c];
        const PackedChart& packed = packing.charts[c];
        EXPECT_LT(packed.map, packing.mapCount);
        EXPECT_EQ(packed.texels.size(), chart.uvs.size());
        if (packed.map >= packing.mapCount || packed.texels.size() != chart.uvs.size()) return 0;
        // A rotation by rotationRadians, the scale, v flipped, a translation.
        const double cs = std::cos(packed.rotationRadians), sn = std::sin(packed.rotationRadians);
        const double s = packing.texelsPerUnit;
        for (size_t v = 0; v < chart.uvs.size(); ++v) {
            const double du = chart.uvs[v][0] - chart.uvs[0][0], dv = chart.uvs[v][1] - chart.uvs[0][1];
            const Point expected{
                {packed.texels[0][0] + s * (cs * du - sn * dv), packed.texels[0][1] - s * (sn * du + cs * dv)}};
            EXPECT_NEAR(packed.texels[v][0], expected[0], 1e-6 * (1.0 + s)) << "chart " << c;
            EXPECT_NEAR(packed.texels[v][1], expected[1], 1e-6 * (1.0 + s)) << "chart " << c;
        }
        // The footprint, dilated, marked in the map.
        std::vector<uint8_t> mine(size_t(size * size), 0);
        uint64_t footprint = 0;
        for (const auto& corner : chart.corners) {
            const std::array<Point, 3> t{packed.texels[corner[0]], packed.texels[corner[1]], packed.texels[corner[2]]};
            // Counter-clockwise with v up is clockwise in (x, y down) coordinates: unmirrored in the image.
            EXPECT_LT(signedUvArea(t[0], t[1], t[2]), 0.0) << "chart " << c;
            const int64_t x0 = int64_t(std::floor(std::min({t[0][0], t[1][0], t[2][0]}))) - 1;
            const int64_t x1 = int64_t(std::floor(std::max({t[0][0], t[1][0], t[2][0]})));
            const int64_t y0 = int64_t(std::floor(std::min({t[0][1], t[1][1], t[2][1]}))) - 1;
            const int64_t y1 = int64_t(std::floor(std::max({t[0][1], t[1][1], t[2][1]})));
            for (int64_t j = y0; j <= y1; ++j)
                for (int64_t i = x0; i <= x1; ++i) {
                    if (!squareMeetsTriangle(i, j, t)) continue;
                    if (i < padding || j < padding || i >= size - padding || j >= size - padding) {
                        ++outside;
                        continue;
                    }
                    uint8_t& m = mine[size_t(j * size + i)];
                    if (m == 0) ++footprint;
                    m = 1;
                }
        }
        total += footprint;
        EXPECT_GE(packed.footprintTexels, footprint) << "chart " << c;
        EXPECT_LE(packed.footprintTexels, footprint + footprint / 20 + 2) << "chart " << c;
        std::vector<int32_t>& map = owner[packed.map];
        for (int64_t j = padding; j < size - padding; ++j)
            for (int64_t i = padding; i < size - padding; ++i) {
                if (!mine[size_t(j * size + i)]) continue;
                for (int64_t y = j - padding; y <= j + padding; ++y)
                    for (int64_t x = i - padding; x <= i + padding; ++x) {
                        EXPECT_TRUE(x >= int64_t(packed.box[0]) && y >= int64_t(packed.box[1]) &&
                                    x < int64_t(packed.box[2]) && y < int64_t(packed.box[3]))
                            << "chart " << c;
                        int32_t& o = map[size_t(y * size + x)];
                        if (o >= 0 && o != int32_t(c)) ++overlaps;
                        o = int32_t(c);
                    }
            }
    }
    EXPECT_EQ(overlaps, 0u) << "texels of one chart's footprint and gutter in another's";
    EXPECT_EQ(outside, 0u) << "footprint texels within the padding of a map's edge";
    uint64_t reported = 0;
    for (const PackedChart& c : packing.charts) reported += c.footprintTexels;
    EXPECT_EQ(reported, packing.footprintTexels);
    EXPECT_NEAR(packing.utilization, double(reported) / (double(packing.mapCount) * double(size * size)), 1e-12);
    return total;
}

bool samePacking(const Packing& a, const Packing& b) {
    if (a.size != b.size || a.mapCount != b.mapCount || a.texelsPerUnit != b.texelsPerUnit ||
        a.charts.size() != b.charts.size())
        return false;
    for (size_t c = 0; c < a.charts.size(); ++c)
        if (a.charts[c].map != b.charts[c].map || a.charts[c].texels != b.charts[c].texels ||
            a.charts[c].box != b.charts[c].box)
            return false;
    return true;
}

TEST(AtlasPack, CubeFacesInOneMap) {
    const Parameterization param = parameterize(atlas_test::cube(4, false));
    ASSERT_EQ(param.charts.size(), 6u);
    PackOptions options;
    options.texelsPerUnit = 10.0;  // each face 20 x 20 texels, 21 x 21 touched, 25 x 25 with the gutter
    const Packing p = pack(param, options);
    expectValidPacking(param, p, options.padding);
    EXPECT_EQ(p.mapCount, 1u);
    EXPECT_EQ(p.size % 4, 0u);
    for (const PackedChart& c : p.charts) {
        EXPECT_EQ(c.box[2] - c.box[0], 25u);
        EXPECT_EQ(c.box[3] - c.box[1], 25u);
        EXPECT_EQ(c.footprintTexels, 21u * 21u);
    }
    EXPECT_EQ(p.footprintTexels, 6u * 21u * 21u);
}

TEST(AtlasPack, GuttersAndEdgesForAnyPadding) {
    ParamOptions split;
    split.maxStretch = 1.02;  // many charts of many shapes
    const Parameterization param = parameterize(atlas_test::sphere(24, 48), split);
    ASSERT_GE(param.charts.size(), 8u);
    for (const uint32_t padding : {0u, 1u, 2u, 5u}) {
        SCOPED_TRACE(padding);
        PackOptions options;
        options.padding = padding;
        options.texelsPerUnit = 40.0;
        options.size = 128;  // several maps
        const Packing p = pack(param, options);
        expectValidPacking(param, p, padding);
        EXPECT_GT(p.mapCount, 1u);
        EXPECT_EQ(p.size, 128u);
    }
}

TEST(AtlasPack, TriangleSoup) {
    std::vector<uint32_t> degenerate;
    const Parameterization param = parameterize(atlas_test::soup(degenerate));
    PackOptions options;
    options.size = 64;
    const Packing p = pack(param, options);
    expectValidPacking(param, p, options.padding);
    EXPECT_EQ(p.mapCount, 1u);
}

TEST(AtlasPack, LongStripIsTurnedToTheAxes) {
    // A 10 x 0.5 strip at 30° in the plane: its smallest rectangle is its own.
    Mesh m;
    const double c = std::cos(atlas_test::kPi / 6.0), s = std::sin(atlas_test::kPi / 6.0);
    for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 1; ++j) {
            const double x = 0.5 * i, y = 0.5 * j;
            m.add(c * x - s * y, s * x + c * y, 0.0);
        }
    for (uint32_t i = 0; i < 20; ++i) {
        m.triangles.push_back({2 * i, 2 * i + 2, 2 * i + 3});
        m.triangles.push_back({2 * i, 2 * i + 3, 2 * i + 1});
    }
    const Parameterization param = parameterize(m);
    ASSERT_EQ(param.charts.size(), 1u);
    PackOptions options;
    options.texelsPerUnit = 10.0;
    const Packing p = pack(param, options);
    expectValidPacking(param, p, options.padding);
    const auto& box = p.charts[0].box;
    const uint32_t w = box[2] - box[0], h = box[3] - box[1];
    EXPECT_EQ(std::max(w, h), 100u + 1u + 4u);
    EXPECT_EQ(std::min(w, h), 5u + 1u + 4u);
}

TEST(AtlasPack, DensityFitsTheSize) {
    ParamOptions split;
    split.maxStretch = 1.05;
    const Parameterization param = parameterize(atlas_test::sphere(24, 48), split);
    for (const uint32_t size : {64u, 256u}) {
        SCOPED_TRACE(size);
        PackOptions options;
        options.size = size;
        const Packing p = pack(param, options);
        expectValidPacking(param, p, options.padding);
        EXPECT_EQ(p.mapCount, 1u);
        EXPECT_EQ(p.size, size);
        EXPECT_GT(p.texelsPerUnit, 0.0);
        std::cout << "sphere in " << size << "²: " << p.texelsPerUnit << " texels per unit, utilization "
                  << p.utilization << "\n";
        // 1 % denser does not fit one map (the packing is not monotone in the density, but nearly).
        options.texelsPerUnit = p.texelsPerUnit * 1.01;
        EXPECT_GT(pack(param, options).mapCount, 1u);
    }
}

TEST(AtlasPack, AutomaticSizeIsTheSmallest) {
    const Parameterization param = parameterize(atlas_test::cylinder(48, 12, 3.0));
    PackOptions options;
    options.texelsPerUnit = 20.0;
    const Packing p = pack(param, options);
    expectValidPacking(param, p, options.padding);
    EXPECT_EQ(p.mapCount, 1u);
    EXPECT_EQ(p.size % 4, 0u);
    options.size = p.size - 4;
    EXPECT_GT(pack(param, options).mapCount, 1u);
    // Over maxSize: maps of maxSize, as many as needed.
    options.size = 0;
    options.maxSize = p.size / 2 + 2;
    const Packing capped = pack(param, options);
    expectValidPacking(param, capped, options.padding);
    EXPECT_EQ(capped.size, options.maxSize);
    EXPECT_GT(capped.mapCount, 1u);
}

TEST(AtlasPack, SamePackingForAnyThreadCount) {
    ParamOptions split;
    split.maxStretch = 1.02;
    const Parameterization param = parameterize(atlas_test::sphere(24, 48), split);
    PackOptions options;
    options.size = 128;
    const Packing reference = pack(param, options);
    for (int threads : {1, 2, 4}) {
        tbb::task_arena arena(threads);
        Packing again;
        arena.execute([&] { again = pack(param, options); });
        EXPECT_TRUE(samePacking(again, reference)) << threads << " threads";
    }
}

TEST(AtlasPack, BadArguments) {
    const Parameterization param = parameterize(atlas_test::cube(1, true));
    const auto code = [&](const PackOptions& o, const Parameterization& p) { return packCharts(p, o).status().code(); };
    PackOptions o;
    o.size = 64;
    EXPECT_EQ(code(o, Parameterization{}), Errc::InvalidArgument);  // no chart
    o = {};
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);  // neither density nor size
    o.texelsPerUnit = -1.0;
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    o.texelsPerUnit = std::nan("");
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    o.texelsPerUnit = INFINITY;
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    o.texelsPerUnit = 10.0;
    o.size = 4;  // not above 2 · padding
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    o.size = 0;
    o.maxSize = 3;
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    o.maxSize = 8192;
    o.size = 16;  // a 2 x 2 face is 21 + 4 texels at 10 per unit
    Result<Packing> r = packCharts(param, o);
    EXPECT_EQ(r.status().code(), Errc::InvalidArgument);
    EXPECT_NE(r.status().message().find("chart 0 needs a map of 25 texels"), std::string::npos) << r.status().message();
    o.size = 0;
    o.texelsPerUnit = 1e12;  // refused before anything is rasterized
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
    Parameterization broken = param;
    broken.charts[0].corners[0][1] = 99;
    o.texelsPerUnit = 10.0;
    EXPECT_EQ(code(o, broken), Errc::InvalidArgument);
    // Six charts of at least 5 x 5 texels with their gutter never fit 8 x 8.
    o.texelsPerUnit = 0.0;
    o.size = 8;
    EXPECT_EQ(code(o, param), Errc::InvalidArgument);
}

// FlightHelmet (94,722 triangles), all primitives as one soup, charts and
// maps at the defaults, packed at 1,300 texels per unit into one 2048² map
// with a padding of 2 (the density search for 2048 finds 1,310.9): utilization
// at least 70 %, and the time.
TEST(AtlasPack, FlightHelmet) {
    const std::string path = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/FlightHelmet/FlightHelmet.gltf";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    Mesh m;
    for (const GltfPrimitive& prim : scene->primitives) {
        const uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), prim.mesh.positions.begin(), prim.mesh.positions.end());
        for (const auto& t : prim.mesh.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    const Parameterization param = parameterize(m);
    PackOptions options;
    options.size = 2048;
    options.texelsPerUnit = 1300.0;
    const auto start = std::chrono::steady_clock::now();
    const Packing p = pack(param, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "FlightHelmet: " << param.charts.size() << " charts in " << p.mapCount << " map of " << p.size
              << "² at " << p.texelsPerUnit << " texels per unit, utilization " << p.utilization << ", in " << seconds
              << " s\n";
    EXPECT_EQ(p.mapCount, 1u);
    EXPECT_GE(p.utilization, 0.70);
    expectValidPacking(param, p, options.padding);
}

}  // namespace
}  // namespace octex
