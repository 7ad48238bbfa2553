// Triangle–box overlap, clipping and surface rasterization (DESIGN.md §4, §7).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "octex/rasterize.h"
#include "octex/triangle_box.h"

namespace octex {
namespace {

using Tri = RasterTriangle;

Vec3d lerpBary(const Tri& t, double b1, double b2) {
    const double b0 = 1.0 - b1 - b2;
    return {b0 * t[0][0] + b1 * t[1][0] + b2 * t[2][0], b0 * t[0][1] + b1 * t[1][1] + b2 * t[2][1],
            b0 * t[0][2] + b1 * t[1][2] + b2 * t[2][2]};
}

double pointBoxDistance(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double d = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
        d2 += d * d;
    }
    return std::sqrt(d2);
}

Tri randomTriangle(std::mt19937& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return {{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}}};
}

TEST(TriangleBox, AgreesWithDenseSampling) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int N = 40;
    int inside = 0, separated = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        const Tri t = randomTriangle(rng, 0.0, 1.0);
        Vec3d lo, hi;
        for (int a = 0; a < 3; ++a) {
            const double c = u(rng), h = 0.02 + 0.2 * u(rng);
            lo[a] = c - h;
            hi[a] = c + h;
        }
        double maxEdge = 0.0;
        for (int e = 0; e < 3; ++e) {
            const auto& p = t[e];
            const auto& q = t[(e + 1) % 3];
            maxEdge = std::max(maxEdge, std::hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]));
        }
        bool anyInside = false;
        double minDist = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= N; ++i)
            for (int j = 0; i + j <= N; ++j) {
                const Vec3d p = lerpBary(t, double(i) / N, double(j) / N);
                const double d = pointBoxDistance(p, lo, hi);
                minDist = std::min(minDist, d);
                bool in = true;
                for (int a = 0; a < 3; ++a) in = in && p[a] > lo[a] + 1e-9 && p[a] < hi[a] - 1e-9;
                anyInside = anyInside || in;
            }
        const bool overlap = triangleBoxOverlap(t[0], t[1], t[2], lo, hi);
        const ClippedPolygon clip = clipTriangleToBox(t[0], t[1], t[2], lo, hi);
        if (anyInside) {
            ++inside;
            EXPECT_TRUE(overlap) << "trial " << trial;
            EXPECT_GT(clip.area, 0.0) << "trial " << trial;
        }
        // Every triangle point is within maxEdge / N of a sample.
        if (minDist > 2.0 * maxEdge / N) {
            ++separated;
            EXPECT_FALSE(overlap) << "trial " << trial;
            EXPECT_TRUE(clip.empty()) << "trial " << trial;
        }
        if (!overlap) {
            EXPECT_TRUE(clip.empty()) << "trial " << trial;
        }
    }
    EXPECT_GT(inside, 200);
    EXPECT_GT(separated, 200);
}

TEST(TriangleBox, TouchingCountsAsOverlap) {
    const Vec3d lo{0.0, 0.0, 0.0}, hi{1.0, 1.0, 1.0};
    // A vertex on the box's corner, the rest outside.
    EXPECT_TRUE(triangleBoxOverlap({1.0, 1.0, 1.0}, {2.0, 1.0, 1.0}, {1.0, 2.0, 1.5}, lo, hi));
    // An edge along a face, the triangle outside.
    EXPECT_TRUE(triangleBoxOverlap({1.0, 0.2, 0.2}, {1.0, 0.8, 0.8}, {2.0, 0.5, 0.5}, lo, hi));
    // Lying in the plane of the top face.
    EXPECT_TRUE(triangleBoxOverlap({0.1, 0.1, 1.0}, {0.9, 0.1, 1.0}, {0.5, 0.9, 1.0}, lo, hi));
    // An edge crossing a box edge without entering: touches at a point (x+y = 2 at (1,1,z)).
    EXPECT_TRUE(triangleBoxOverlap({2.0, 0.0, 0.5}, {0.0, 2.0, 0.5}, {2.0, 2.0, 0.5}, lo, hi));
    // The same a little further away: separated by the edge × axis test only.
    EXPECT_FALSE(triangleBoxOverlap({2.0, 0.0 + 1e-9, 0.5}, {0.0 + 1e-9, 2.0, 0.5}, {2.0, 2.0, 0.5}, lo, hi));
    // A tilted triangle whose plane passes just outside a corner (normal-axis separation).
    EXPECT_FALSE(triangleBoxOverlap({3.0 + 1e-9, 0.0, 0.0}, {0.0, 3.0 + 1e-9, 0.0}, {0.0, 0.0, 3.0 + 1e-9},
                                    {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}));
    EXPECT_TRUE(triangleBoxOverlap({3.0, 0.0, 0.0}, {0.0, 3.0, 0.0}, {0.0, 0.0, 3.0}, lo, hi));
    // The touching part clipped: in the face plane it has area, along an edge none.
    const ClippedPolygon face = clipTriangleToBox({0.1, 0.1, 1.0}, {0.9, 0.1, 1.0}, {0.5, 0.9, 1.0}, lo, hi);
    EXPECT_NEAR(face.area, 0.5 * 0.8 * 0.8, 1e-15);
    const ClippedPolygon edge = clipTriangleToBox({1.0, 0.2, 0.2}, {1.0, 0.8, 0.8}, {2.0, 0.5, 0.5}, lo, hi);
    EXPECT_FALSE(edge.empty());
    EXPECT_EQ(edge.area, 0.0);
}

TEST(Clip, AreasOverGridSumToTriangleArea) {
    std::mt19937 rng(777);
    const int n = 8;
    for (int trial = 0; trial < 40; ++trial) {
        const Tri t = randomTriangle(rng, 0.0, 1.0);
        double sum = 0.0;
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const Vec3d lo{double(i) / n, double(j) / n, double(k) / n};
                    const Vec3d hi{double(i + 1) / n, double(j + 1) / n, double(k + 1) / n};
                    const ClippedPolygon c = clipTriangleToBox(t[0], t[1], t[2], lo, hi);
                    sum += c.area;
                    for (size_t v = 0; v < c.count; ++v) {
                        const auto& cv = c.vertices[v];
                        const Vec3d p = lerpBary(t, cv.bary[1], cv.bary[2]);
                        EXPECT_NEAR(cv.bary[0] + cv.bary[1] + cv.bary[2], 1.0, 1e-12);
                        for (int a = 0; a < 3; ++a) {
                            EXPECT_NEAR(p[a], cv.position[a], 1e-12);
                            EXPECT_GE(cv.position[a], lo[a]);
                            EXPECT_LE(cv.position[a], hi[a]);
                        }
                    }
                }
        const double area = triangleArea(t[0], t[1], t[2]);
        EXPECT_NEAR(sum, area, 1e-9 * area) << "trial " << trial;
    }
}

// Leaves of a tree: cell → decoded value, plus the leaves' parent flags.
struct LeafDump {
    std::map<std::tuple<uint32_t, uint32_t, uint32_t>, std::array<float, 4>> values;
    int depth = -1;
};

LeafDump dumpLeaves(const Octree& tree) {
    struct V {
        const Octree& tree;
        LeafDump& out;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex, int, const CellCoord& c, const uint8_t* value) {
            std::array<float, 4> v{};
            decodeValue(tree.layout(), value, v.data());
            out.values[{c.i, c.j, c.k}] = v;
            out.depth = c.depth;
        }
    };
    LeafDump d;
    tree.visitDepthFirst(V{tree, d});
    return d;
}

ChannelLayout linearF32(int channels) {
    ChannelLayout l;
    l.channels = uint8_t(channels);
    l.type = SampleType::F32;
    l.space = ColorSpace::Linear;
    l.role = Role::Other;
    return l;
}

RasterInput unitInput(std::vector<Tri> tris, int depth, const ColorSource* colour, ChannelLayout layout) {
    RasterInput in;
    in.triangles = std::move(tris);
    in.layout = layout;
    in.root = RootCube{{0.0, 0.0, 0.0}, 1.0};
    in.depth = depth;
    in.color = colour;
    return in;
}

std::vector<Tri> randomMesh(std::mt19937& rng, size_t count, double size) {
    std::uniform_real_distribution<double> u(0.05, 0.95), d(-size, size);
    std::vector<Tri> out;
    for (size_t t = 0; t < count; ++t) {
        const Vec3d c{u(rng), u(rng), u(rng)};
        Tri tri;
        for (auto& v : tri)
            for (int a = 0; a < 3; ++a) v[a] = std::clamp(c[a] + d(rng), 0.0, 1.0);
        out.push_back(tri);
    }
    return out;
}

TEST(Rasterize, ConstantColourEverywhere) {
    std::mt19937 rng(1);
    const FunctionColorSource colour([](const SurfaceSample&, float* out) {
        out[0] = 0.25f, out[1] = 0.5f, out[2] = 0.75f, out[3] = 1.0f;
    });
    for (const ChannelLayout& layout : {linearF32(3), ChannelLayout{}}) {
        RasterReport rep;
        auto tree = rasterizeSurface(unitInput(randomMesh(rng, 50, 0.15), 5, &colour, layout), {}, &rep);
        ASSERT_TRUE(tree.isOk()) << tree.status().message();
        const LeafDump d = dumpLeaves(*tree);
        ASSERT_GT(d.values.size(), 50u);
        EXPECT_EQ(rep.cells, d.values.size());
        EXPECT_EQ(d.depth, 5);
        float expect[4] = {0.25f, 0.5f, 0.75f, 1.0f};
        std::array<uint8_t, 16> enc{};
        encodeValue(layout, expect, enc.data());
        decodeValue(layout, enc.data(), expect);
        for (const auto& [cell, v] : d.values)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[size_t(c)], expect[c], 1e-6);
    }
}

TEST(Rasterize, FlatQuadCoversExactlyItsCells) {
    // x in [0.21, 0.77], y in [0.13, 0.58], z = 0.3; depth 4 (cells of 1/16).
    const Vec3d a{0.21, 0.13, 0.3}, b{0.77, 0.13, 0.3}, c{0.77, 0.58, 0.3}, d{0.21, 0.58, 0.3};
    const FunctionColorSource colour([](const SurfaceSample&, float* out) { out[0] = 1.0f; });
    auto tree = rasterizeSurface(unitInput({{a, b, c}, {a, c, d}}, 4, &colour, linearF32(1)), {});
    ASSERT_TRUE(tree.isOk());
    std::set<std::tuple<uint32_t, uint32_t, uint32_t>> expected, got;
    for (uint32_t i = 3; i <= 12; ++i)
        for (uint32_t j = 2; j <= 9; ++j) expected.insert({i, j, 4u});
    for (const auto& [cell, v] : dumpLeaves(*tree).values) {
        got.insert(cell);
        EXPECT_NEAR(v[0], 1.0f, 1e-6);
    }
    EXPECT_EQ(got, expected);
    // Normal +z (counter-clockwise seen from +z), ORed up to the root.
    EXPECT_EQ(tree->normalFlags(Octree::kRoot), kNormalPosZ);
}

TEST(Rasterize, LinearColourGivesTheCellAverage) {
    std::mt19937 rng(99);
    const std::vector<Tri> tris = randomMesh(rng, 12, 0.3);
    const int depth = 3, n = 1 << depth;
    const FunctionColorSource colour([](const SurfaceSample& s, float* out) {
        out[0] = float(s.position[0]);
        out[1] = float(2.0 * s.position[1] - s.position[2]);
        out[2] = float(s.bary[0]);
    });
    // Colour of a triangle point by the same formulas, in double.
    RasterOptions opt;
    opt.samplesPerEdge = 2;
    auto tree = rasterizeSurface(unitInput(tris, depth, &colour, linearF32(2)), opt);
    ASSERT_TRUE(tree.isOk());
    const LeafDump d = dumpLeaves(*tree);
    size_t checked = 0;
    for (const auto& [cell, v] : d.values) {
        const auto [i, j, k] = cell;
        const Vec3d lo{double(i) / n, double(j) / n, double(k) / n};
        const Vec3d hi{double(i + 1) / n, double(j + 1) / n, double(k + 1) / n};
        // ∫ position dA over the clipped polygons: area × centroid, fan by fan.
        double area = 0.0, mx = 0.0, my = 0.0;
        for (const Tri& t : tris) {
            const ClippedPolygon c = clipTriangleToBox(t[0], t[1], t[2], lo, hi);
            for (size_t f = 1; f + 1 < c.count; ++f) {
                const Vec3d& p = c.vertices[0].position;
                const Vec3d& q = c.vertices[f].position;
                const Vec3d& r = c.vertices[f + 1].position;
                const double ar = triangleArea(p, q, r);
                area += ar;
                mx += ar * (p[0] + q[0] + r[0]) / 3.0;
                my += ar * ((2.0 * p[1] - p[2]) + (2.0 * q[1] - q[2]) + (2.0 * r[1] - r[2])) / 3.0;
            }
        }
        if (area < 1e-8) continue;  // touching-only or sliver cells: not an average
        EXPECT_NEAR(v[0], mx / area, 2e-6);
        EXPECT_NEAR(v[1], my / area, 2e-6);
        ++checked;
    }
    EXPECT_GT(checked, 30u);
}

TEST(Rasterize, CornerUvsAreInterpolated) {
    // One triangle inside one depth-1 cell: its average UV is the UVs' centroid.
    const FunctionColorSource colour([](const SurfaceSample& s, float* out) {
        out[0] = float(s.uv[0]);
        out[1] = float(s.uv[1]);
    });
    for (double spacing : {0.0, 0.01}) {
        RasterInput in = unitInput({{{{0.1, 0.1, 0.2}, {0.4, 0.1, 0.2}, {0.1, 0.3, 0.3}}}}, 1, &colour, linearF32(2));
        in.cornerUvs = {{{{0.0, 0.0}, {0.9, 0.0}, {0.0, 0.6}}}};
        RasterOptions opt;
        opt.uvSpacing = spacing;
        auto tree = rasterizeSurface(in, opt);
        ASSERT_TRUE(tree.isOk());
        const LeafDump d = dumpLeaves(*tree);
        ASSERT_EQ(d.values.size(), 1u);
        EXPECT_NEAR(d.values.begin()->second[0], 0.3, 1e-6);
        EXPECT_NEAR(d.values.begin()->second[1], 0.2, 1e-6);
    }
}

TEST(Rasterize, ASurfaceOnACellBoundaryFillsOneLayer) {
    // A square in the plane z = 0.5, a cell boundary at every depth: only the cells above it.
    const std::vector<Tri> square = {{{{0.1, 0.1, 0.5}, {0.9, 0.1, 0.5}, {0.9, 0.9, 0.5}}},
                                     {{{0.1, 0.1, 0.5}, {0.9, 0.9, 0.5}, {0.1, 0.9, 0.5}}}};
    const FunctionColorSource colour([](const SurfaceSample&, float* out) { out[0] = 1.0f; });
    auto tree = rasterizeSurface(unitInput(square, 4, &colour, linearF32(1)), {});
    ASSERT_TRUE(tree.isOk());
    std::set<uint32_t> layers;
    size_t cells = 0;
    for (const auto& [cell, v] : dumpLeaves(*tree).values) {
        layers.insert(std::get<2>(cell));
        ++cells;
    }
    EXPECT_EQ(layers, std::set<uint32_t>{8});
    EXPECT_EQ(cells, 14u * 14u);  // x and y from 0.1 to 0.9: cells 1..14
}

TEST(Rasterize, LeafSetEqualsOwnedOverlapSet) {
    std::mt19937 rng(5);
    std::vector<Tri> tris = randomMesh(rng, 25, 0.2);
    // Triangles with vertices and edges exactly on cell boundaries (touching cases).
    tris.push_back({{{0.25, 0.25, 0.25}, {0.5, 0.25, 0.25}, {0.25, 0.5, 0.25}}});
    tris.push_back({{{0.5, 0.5, 0.5}, {0.75, 0.625, 0.5625}, {0.5625, 0.75, 0.6}}});
    const int depth = 4, n = 1 << depth;
    const FunctionColorSource colour([](const SurfaceSample& s, float* out) { out[0] = float(s.position[2]); });
    RasterReport rep;
    auto tree = rasterizeSurface(unitInput(tris, depth, &colour, linearF32(1)), {}, &rep);
    ASSERT_TRUE(tree.isOk());
    std::set<std::tuple<uint32_t, uint32_t, uint32_t>> expected, got;
    uint64_t pairs = 0;
    for (uint32_t k = 0; k < uint32_t(n); ++k)
        for (uint32_t j = 0; j < uint32_t(n); ++j)
            for (uint32_t i = 0; i < uint32_t(n); ++i) {
                const Vec3d lo{double(i) / n, double(j) / n, double(k) / n};
                const Vec3d hi{double(i + 1) / n, double(j + 1) / n, double(k + 1) / n};
                for (const Tri& t : tris)
                    if (triangleBoxOverlap(t[0], t[1], t[2], lo, hi) &&
                        cellOwnsPart(clipTriangleToBox(t[0], t[1], t[2], lo, hi), hi)) {
                        expected.insert({i, j, k});
                        ++pairs;
                    }
            }
    for (const auto& [cell, v] : dumpLeaves(*tree).values) got.insert(cell);
    EXPECT_EQ(got, expected);
    EXPECT_EQ(rep.pairs, pairs);
    EXPECT_EQ(rep.cells, expected.size());
}

TEST(Rasterize, DeterministicForAnyThreadCount) {
    std::mt19937 rng(2024);
    RasterInput in;
    const FunctionColorSource colour([](const SurfaceSample& s, float* out) {
        out[0] = float(0.5 + 0.5 * std::sin(40.0 * s.position[0]));
        out[1] = float(0.5 + 0.5 * std::cos(31.0 * s.position[1] + s.position[2]));
        out[2] = float(s.uv[0]);
    });
    in = unitInput(randomMesh(rng, 3000, 0.03), 7, &colour, ChannelLayout{});
    for (size_t t = 0; t < in.triangles.size(); ++t) in.cornerUvs.push_back({{{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}});
    RasterOptions opt;
    opt.samplesPerEdge = 2;
    opt.uvSpacing = 0.2;
    auto run = [&](int threads) {
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
        auto tree = rasterizeSurface(in, opt);
        EXPECT_TRUE(tree.isOk());
        return std::move(tree).value();
    };
    const Octree one = run(1);
    const Octree two = run(2);
    const Octree four = run(4);
    EXPECT_GT(one.leafCount(), 1000u);
    EXPECT_TRUE(one == two);
    EXPECT_TRUE(one == four);
}

TEST(Rasterize, DegenerateAndNonFiniteTrianglesAreSkipped) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const Tri good{{{0.1, 0.1, 0.1}, {0.4, 0.1, 0.1}, {0.1, 0.4, 0.1}}};
    const std::vector<Tri> tris = {
        good,
        {{{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {0.3, 0.3, 0.3}}},  // collinear
        {{{0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}}},  // a point
        {{{nan, 0.1, 0.1}, {0.4, 0.1, 0.1}, {0.1, 0.4, 0.1}}},
        {{{0.1, 0.1, 0.1}, {inf, 0.1, 0.1}, {0.1, 0.4, 0.1}}},
    };
    const FunctionColorSource colour([](const SurfaceSample&, float* out) { out[0] = 0.5f; });
    RasterReport rep;
    auto tree = rasterizeSurface(unitInput(tris, 3, &colour, linearF32(1)), {}, &rep);
    ASSERT_TRUE(tree.isOk());
    EXPECT_EQ(rep.triangles, 5u);
    EXPECT_EQ(rep.skippedDegenerate, 2u);
    EXPECT_EQ(rep.skippedNonFinite, 2u);
    RasterReport alone;
    auto ref = rasterizeSurface(unitInput({good}, 3, &colour, linearF32(1)), {}, &alone);
    ASSERT_TRUE(ref.isOk());
    EXPECT_TRUE(*tree == *ref);
    EXPECT_EQ(rep.cells, alone.cells);
    // A NaN UV is non-finite too.
    RasterInput in = unitInput({good}, 3, &colour, linearF32(1));
    in.cornerUvs = {{{{0.0, 0.0}, {nan, 0.0}, {0.0, 1.0}}}};
    auto withUv = rasterizeSurface(in, {}, &rep);
    ASSERT_TRUE(withUv.isOk());
    EXPECT_EQ(rep.skippedNonFinite, 1u);
    EXPECT_EQ(rep.cells, 0u);
}

TEST(Rasterize, StopsWhenItsRecordsOutgrowTheMemoryLimit) {
    // Two triangles across the cube at depth 9: about 2 · 512² (cell, triangle) records.
    const FunctionColorSource colour([](const SurfaceSample&, float* out) { out[0] = 0.5f; });
    const std::vector<Tri> tris = {{{{0.0, 0.0, 0.3}, {1.0, 0.0, 0.3}, {0.0, 1.0, 0.3}}},
                                   {{{1.0, 0.0, 0.3}, {1.0, 1.0, 0.3}, {0.0, 1.0, 0.3}}}};
    RasterOptions small;
    small.limits.maxMemoryBytes = size_t(4) << 20;
    auto refused = rasterizeSurface(unitInput(tris, 9, &colour, linearF32(1)), small);
    ASSERT_FALSE(refused.isOk());
    EXPECT_EQ(refused.status().code(), Errc::LimitExceeded);
    EXPECT_NE(refused.status().message().find("memory limit"), std::string::npos) << refused.status().message();
    // Room for them: the same surface bakes.
    RasterOptions roomy;
    roomy.limits.maxMemoryBytes = size_t(512) << 20;
    RasterReport rep;
    auto baked = rasterizeSurface(unitInput(tris, 9, &colour, linearF32(1)), roomy, &rep);
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    EXPECT_EQ(rep.cells, 512u * 512u);
}

TEST(Rasterize, RejectsBadArguments) {
    const FunctionColorSource colour([](const SurfaceSample&, float* out) { out[0] = 0.5f; });
    const Tri good{{{0.1, 0.1, 0.1}, {0.4, 0.1, 0.1}, {0.1, 0.4, 0.1}}};
    EXPECT_EQ(rasterizeSurface(unitInput({good}, 0, &colour, linearF32(1)), {}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(rasterizeSurface(unitInput({good}, 21, &colour, linearF32(1)), {}).status().code(),
              Errc::InvalidArgument);
    EXPECT_EQ(rasterizeSurface(unitInput({good}, 3, nullptr, linearF32(1)), {}).status().code(), Errc::InvalidArgument);
    RasterInput in = unitInput({good}, 3, &colour, linearF32(1));
    in.cornerUvs.resize(2);
    EXPECT_EQ(rasterizeSurface(in, {}).status().code(), Errc::InvalidArgument);
    RasterOptions opt;
    opt.samplesPerEdge = 0;
    EXPECT_EQ(rasterizeSurface(unitInput({good}, 3, &colour, linearF32(1)), opt).status().code(),
              Errc::InvalidArgument);
}

}  // namespace
}  // namespace octex
