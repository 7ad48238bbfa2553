// The look-up's invariants (DESIGN.md §3, lookup.h) as properties on generated, seeded data:
// the documented reconstruction at uniform depth, linear precision at mixed depths,
// continuity across every change of depth, refinement invariance; cached against fresh
// descents, batches against single look-ups at any thread count, points outside the cube.
// Measured figures are printed ("[ measure ]") and recorded as test properties.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

#include "lookup_reference.h"
#include "octex/lookup.h"
#include "octex/octree.h"

namespace octex {
namespace {

using Point = std::array<double, 3>;
using ref::Color;
using ref::Model;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ChannelLayout f32(uint8_t channels, ColorSpace space = ColorSpace::Linear) {
    return ChannelLayout{channels, SampleType::F32, space, Role::Other, false};
}
ChannelLayout srgb8() { return ChannelLayout{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false}; }

int order(Filter f) { return f == Filter::Quartic ? 5 : 3; }

void measure(const std::string& key, double value) {
    std::ostringstream s;
    s << value;
    ::testing::Test::RecordProperty(key, s.str());
    std::cout << "[ measure  ] " << key << " = " << value << "\n";
}

std::vector<float> look(Sampler& s, const Point& p, Filter f) {
    std::vector<float> out(s.info().layout.channels, -1.0f);
    const Status st = s.sample(p, f, out.data());
    EXPECT_TRUE(st) << st.message();
    return out;
}

// A random point in the box [lo, hi] of the unit cube mapped to the root cube.
Point randomIn(std::mt19937& rng, const RootCube& root, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    Point p;
    for (int a = 0; a < 3; ++a) p[size_t(a)] = root.origin[size_t(a)] + root.edge * u(rng);
    return p;
}

// Position of p in the unit cube.
Point unit(const RootCube& root, const Point& p) {
    return {(p[0] - root.origin[0]) / root.edge, (p[1] - root.origin[1]) / root.edge,
            (p[2] - root.origin[2]) / root.edge};
}

// A smooth colour field over the unit cube, in [0.1, 0.9], like a painted texture.
Color smoothField(const Point& u) {
    Color c{};
    c[0] = 0.5 + 0.3 * std::sin(6.0 * u[0] + 2.0 * u[1]) * std::cos(5.0 * u[2]);
    c[1] = 0.5 + 0.3 * std::sin(4.0 * u[1] - 3.0 * u[2] + 1.0);
    c[2] = 0.5 + 0.3 * std::cos(7.0 * u[0] + 5.0 * u[2]);
    return c;
}

Color randomColor(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return {u(rng), u(rng), u(rng), u(rng)};
}

// Every cell of `depth` whose unit-cube centre passes `keep` becomes a leaf of colour `color`.
template <typename Keep, typename ColorOf>
void fillDepth(Model& m, int depth, Keep keep, ColorOf color) {
    const uint32_t n = 1u << depth;
    for (uint32_t k = 0; k < n; ++k)
        for (uint32_t j = 0; j < n; ++j)
            for (uint32_t i = 0; i < n; ++i) {
                const CellCoord c{depth, i, j, k};
                const Point u = unit(m.root(), m.root().cellCenter(c));
                if (keep(u)) m.addLeaf(c, color(c, u));
            }
}

// The model's leaves in depth-first order (deterministic whatever the hash order).
std::vector<CellCoord> sortedLeaves(const Model& m) {
    std::vector<CellCoord> cells;
    for (const auto& kv : m.leaves()) cells.push_back(cellFromKey(kv.first));
    std::sort(cells.begin(), cells.end(), depthFirstLess);
    return cells;
}

// Refines `count` leaves picked at random points of the unit box [lo, hi] with
// the order-n rule, up to maxDepth.
void refineRandomly(Model& m, std::mt19937& rng, int count, double lo, double hi, int n) {
    for (int done = 0, tries = 0; done < count && tries < 50 * count; ++tries) {
        const auto leaf = m.leafAt(randomIn(rng, m.root(), lo, hi));
        if (!leaf || leaf->depth >= m.maxDepth()) continue;
        m.refine(*leaf, n);
        ++done;
    }
}

Octree buildTree(const Model& m) {
    auto t = m.build();
    EXPECT_TRUE(t) << t.status().message();
    return std::move(t).value();
}

// The B-spline over a stencil (lookup.h: the finish), channel ch: value and coverage.
std::pair<double, double> bsplineFromStencil(const Stencil& s, size_t ch) {
    const int n = s.size;
    const auto wx = ref::axisWeights(n, s.local[0]), wy = ref::axisWeights(n, s.local[1]),
               wz = ref::axisWeights(n, s.local[2]);
    double num = 0.0, cov = 0.0;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double w = wx[size_t(x)] * wy[size_t(y)] * wz[size_t(z)];
                num += w * s.premultiplied[size_t(x + n * (y + n * z))][ch];
                cov += w * s.coverage[size_t(x + n * (y + n * z))];
            }
    return {cov > 0 ? num / cov : kNaN, cov};
}

// Trilinear over the 2×2×2 cells of the stencil nearest the point (premultiplied, divided):
// what finishing as the paper writes would give, channel ch.
double trilinearFromStencil(const Stencil& s, size_t ch) {
    const int n = s.size, h = n / 2;
    int lo[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
        const double l = s.local[size_t(a)];
        lo[a] = l < 0.5 ? h - 1 : h;
        t[a] = l < 0.5 ? l + 0.5 : l - 0.5;
    }
    double num = 0.0, cov = 0.0;
    for (int c = 0; c < 8; ++c) {
        const int b[3] = {c & 1, c >> 1 & 1, c >> 2 & 1};
        double w = 1.0;
        for (int a = 0; a < 3; ++a) w *= b[a] ? t[a] : 1.0 - t[a];
        const size_t idx = size_t((lo[0] + b[0]) + n * ((lo[1] + b[1]) + n * (lo[2] + b[2])));
        num += w * s.premultiplied[idx][ch];
        cov += w * s.coverage[idx];
    }
    return cov > 0 ? num / cov : kNaN;
}

// ---------------------------------------------------------------------------------------------
// The reference itself: its B-spline and mask are the ones lookup.h documents.

TEST(LookupReference, BSplineAndMaskAreTheDocumentedOnes) {
    // Per axis, the header's virtual-cell weights: 3/4 and 1/4 (N = 3), 10/16, 5/16, 1/16 (N = 5).
    EXPECT_DOUBLE_EQ(ref::childWeight(3, 4, 2), 0.75);
    EXPECT_DOUBLE_EQ(ref::childWeight(3, 4, 1), 0.25);
    EXPECT_DOUBLE_EQ(ref::childWeight(3, 5, 3), 0.25);
    EXPECT_DOUBLE_EQ(ref::childWeight(3, 4, 3), 0.0);
    EXPECT_DOUBLE_EQ(ref::childWeight(5, 4, 2), 10.0 / 16);
    EXPECT_DOUBLE_EQ(ref::childWeight(5, 4, 1), 5.0 / 16);
    EXPECT_DOUBLE_EQ(ref::childWeight(5, 4, 3), 1.0 / 16);
    EXPECT_DOUBLE_EQ(ref::childWeight(5, 5, 3), 5.0 / 16);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 7.0);
    for (int n : {3, 5}) {
        for (int s = 0; s < 200; ++s) {
            // Two-scale relation B(x) = sum_j mask_j B(2x - j), and the weights sum to 1.
            const double x = u(rng);
            double fine = 0.0;
            for (int j = 0; j <= n; ++j) fine += ref::refinementMask(n, j) * ref::cardinalBSpline(n, 2 * x - j);
            EXPECT_NEAR(fine, ref::cardinalBSpline(n, x), 1e-12);
            const auto w = ref::axisWeights(n, std::fmod(std::fabs(x), 1.0));
            double sum = 0.0;
            for (double v : w) sum += v;
            EXPECT_NEAR(sum, 1.0, 1e-12);
        }
    }
}

// Smooth and Quartic look-ups of m's tree at `points` random points of the unit
// box [lo, hi] against the reference descent: NaN exactly where it has no
// colour, else the same value and stopping depth; at least `minColoured`
// points with colour.
void expectLibraryEqualsReference(Model& m, std::mt19937& rng, int points, double lo, double hi, int minColoured) {
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        Sampler sampler(access);
        int coloured = 0;
        for (int s = 0; s < points; ++s) {
            const Point p = randomIn(rng, m.root(), lo, hi);
            const ref::Lookup want = m.lookup(p, order(f));
            const std::vector<float> got = look(sampler, p, f);
            if (want.coverage == 0.0) {
                for (float v : got) EXPECT_TRUE(std::isnan(v));
                continue;
            }
            if (want.coverage < 1e-4) continue;
            ++coloured;
            EXPECT_EQ(sampler.lastStencil().depth, want.depth);
            for (size_t ch = 0; ch < 3; ++ch) ASSERT_NEAR(got[ch], want.value[ch], 1e-5) << "channel " << ch;
        }
        EXPECT_GT(coloured, minColoured);
    }
}

// The library against the reference descent on a shell of mixed depths with held values:
// the same value, coverage zero exactly where it has no colour, the same stopping depth.
TEST(LookupReference, LibraryEqualsTheReferenceDescent) {
    std::mt19937 rng(5);
    Model m(f32(3), RootCube{{-0.5, 1.0, 0.0}, 2.0}, 7);
    fillDepth(
        m, 4,
        [](const Point& u) {
            const double r = std::hypot(u[0] - 0.5, u[1] - 0.5, u[2] - 0.5);
            return r > 0.22 && r < 0.34;
        },
        [&](const CellCoord&, const Point&) { return randomColor(rng); });
    refineRandomly(m, rng, 150, 0.1, 0.9, 3);
    expectLibraryEqualsReference(m, rng, 1500, 0.1, 0.9, 300);
}

TEST(LookupReference, HeldValuesShallowerThanEveryLeafAreFound) {
    // The look-up skips looking for held values above the shallowest depth
    // holding colour (NodeBlock::colourDepth): held values on nodes far above
    // every leaf, beside empty space, must still be found.
    std::mt19937 rng(11);
    Model m(f32(3), RootCube{{0.0, 0.0, 0.0}, 1.0}, 7);
    fillDepth(
        m, 6, [](const Point& u) { return std::hypot(u[0] - 0.7, u[1] - 0.7, u[2] - 0.7) < 0.06; },
        [&](const CellCoord&, const Point&) { return randomColor(rng); });
    const CellCoord leaf = sortedLeaves(m).front();
    m.setHeld(leaf.ancestor(2), {0.9, 0.1, 0.2, 1.0});
    m.setHeld(leaf.ancestor(4), {0.2, 0.8, 0.3, 1.0});
    // Most of the cube has colour: the depth-2 held value's.
    expectLibraryEqualsReference(m, rng, 3000, 0.0, 1.0, 1000);
}

// ---------------------------------------------------------------------------------------------
// 1. Uniform depth, no held values: the documented B-spline computed directly.

// The B-spline of order n over the leaves of a uniform-depth model at p: premultiplied colour
// and coverage, cells outside the cube or without a leaf empty. Written from the definition,
// not from the descent.
ref::Lookup directBSpline(const Model& m, int depth, const Point& p, int n) {
    ref::Lookup r;
    r.value.fill(kNaN);
    std::array<int64_t, 3> c{};
    std::array<std::array<double, 5>, 3> w{};
    for (int a = 0; a < 3; ++a) {
        const double u = m.root().cellUnits(p[size_t(a)], a, depth);
        c[size_t(a)] = int64_t(std::floor(u));
        w[size_t(a)] = ref::axisWeights(n, u - double(c[size_t(a)]));
    }
    const int h = n / 2;
    const int64_t size = int64_t(1) << depth;
    Color num{};
    for (int z = -h; z <= h; ++z)
        for (int y = -h; y <= h; ++y)
            for (int x = -h; x <= h; ++x) {
                const int64_t i = c[0] + x, j = c[1] + y, k = c[2] + z;
                if (i < 0 || j < 0 || k < 0 || i >= size || j >= size || k >= size) continue;
                const auto it = m.leaves().find(cellKey(CellCoord{depth, uint32_t(i), uint32_t(j), uint32_t(k)}));
                if (it == m.leaves().end()) continue;
                const double wt = w[0][size_t(x + h)] * w[1][size_t(y + h)] * w[2][size_t(z + h)];
                for (size_t ch = 0; ch < 4; ++ch) num[ch] += wt * it->second[ch];
                r.coverage += wt;
            }
    if (r.coverage > 0)
        for (size_t ch = 0; ch < 4; ++ch) r.value[ch] = num[ch] / r.coverage;
    return r;
}

TEST(LookupInvariants, UniformDepthIsTheBSplineComputedDirectly) {
    const int depth = 4;
    const RootCube root{{-1.0, 0.5, 2.0}, 2.0};
    std::mt19937 rng(11);
    Model m(f32(3), root, 6);
    // A ball of leaves, random holes in its outer part: full neighbourhoods inside, empty cells
    // among and around the leaves.
    fillDepth(
        m, depth,
        [&](const Point& u) {
            const double r = std::hypot(u[0] - 0.5, u[1] - 0.45, u[2] - 0.55);
            return r < 0.3 || (r < 0.42 && rng() % 6 != 0);
        },
        [&](const CellCoord&, const Point&) { return randomColor(rng); });
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        Sampler sampler(access);
        int full = 0, partial = 0, none = 0;
        double maxErr = 0.0, maxStencilErr = 0.0;
        for (int s = 0; s < 3000; ++s) {
            const Point p = s % 2 ? randomIn(rng, root, 0.0, 1.0) : randomIn(rng, root, 0.35, 0.65);
            const ref::Lookup want = directBSpline(m, depth, p, order(f));
            const std::vector<float> got = look(sampler, p, f);
            if (want.coverage == 0.0) {
                ++none;
                for (float v : got) EXPECT_TRUE(std::isnan(v)) << "no colour expected at a point";
                continue;
            }
            (want.coverage > 1.0 - 1e-12 ? full : partial) += 1;
            if (want.coverage < 1e-4) continue;  // a threshold on tiny coverage is the library's call
            for (size_t ch = 0; ch < 3; ++ch) {
                ASSERT_FALSE(std::isnan(got[ch])) << "coverage " << want.coverage;
                maxErr = std::max(maxErr, std::fabs(got[ch] - want.value[ch]));
                ASSERT_NEAR(got[ch], want.value[ch], 1e-5) << "channel " << ch << " coverage " << want.coverage;
            }
            // The stencil is the N×N×N cells at the stopping depth, and the value is its B-spline.
            const Stencil& st = sampler.lastStencil();
            ASSERT_EQ(st.size, order(f));
            EXPECT_EQ(st.depth, depth);
            maxStencilErr = std::max(maxStencilErr, std::fabs(bsplineFromStencil(st, 0).first - got[0]));
        }
        EXPECT_LT(maxStencilErr, 1e-5);
        // The data exercise every case.
        EXPECT_GT(full, 100);
        EXPECT_GT(partial, 100);
        EXPECT_GT(none, 100);
        measure(std::string("uniform_depth_max_error_") + toString(f), maxErr);
    }
    // Nearest: the leaf's value, NaN in an empty cell.
    Sampler sampler(access);
    for (int s = 0; s < 2000; ++s) {
        const Point p = randomIn(rng, root, 0.0, 1.0);
        const std::vector<float> got = look(sampler, p, Filter::Nearest);
        const auto it = m.leaves().find(cellKey(*root.cellAt(p, depth)));
        for (size_t ch = 0; ch < 3; ++ch) {
            if (it == m.leaves().end())
                EXPECT_TRUE(std::isnan(got[ch]));
            else
                EXPECT_EQ(got[ch], float(it->second[ch]));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Linear precision at a random mix of depths, built by refinement (nodes hold values).

TEST(LookupInvariants, LinearFunctionsAreReproducedAtMixedDepths) {
    const RootCube root{{0.25, -3.0, 1.0}, 4.0};
    const ChannelLayout layout = f32(3, ColorSpace::Data);
    const auto linear = [&](const Point& p) {
        const Point u = unit(root, p);
        return Color{0.3 + 1.2 * u[0] - 0.7 * u[1] + 0.4 * u[2], -0.5 + 0.9 * u[1] + 1.1 * u[2],
                     1.0 - 0.8 * u[0] + 0.6 * u[2], 0.0};
    };
    Model m(layout, root, 8);
    fillDepth(
        m, 4, [](const Point&) { return true; },
        [&](const CellCoord& c, const Point&) { return linear(root.cellCenter(c)); });
    // Refinement keeps the leaf's value as held value; the rule gives a linear function's
    // children its values at their centres, set here exactly.
    std::mt19937 rng(23);
    for (int done = 0; done < 700;) {
        const auto leaf = m.leafAt(randomIn(rng, root, 0.2, 0.8));
        if (!leaf || leaf->depth >= m.maxDepth()) continue;
        std::array<Color, 8> kids;
        for (int c = 0; c < 8; ++c) kids[size_t(c)] = linear(root.cellCenter(leaf->child(c)));
        m.split(*leaf, kids);
        ++done;
    }
    // The tops of the tree hold values too, as if refined from the root.
    for (const auto& kv : m.nodes())
        if (!kv.second) m.setHeld(cellFromKey(kv.first), linear(root.cellCenter(cellFromKey(kv.first))));
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        Sampler sampler(access);
        double maxErr = 0.0;
        std::array<int, kMaxDepth + 1> depths{};
        // Four cells of depth 4 from every face: the neighbourhoods are full.
        for (int s = 0; s < 3000; ++s) {
            const Point p = randomIn(rng, root, 0.25, 0.75);
            const std::vector<float> got = look(sampler, p, f);
            const Color want = linear(p);
            for (size_t ch = 0; ch < 3; ++ch) {
                maxErr = std::max(maxErr, std::fabs(got[ch] - want[ch]));
                ASSERT_NEAR(got[ch], want[ch], 2e-5) << "channel " << ch;
            }
            ++depths[size_t(sampler.lastStencil().depth)];
        }
        int distinct = 0;
        for (int c : depths) distinct += c > 0;
        EXPECT_GE(distinct, 3) << "the look-ups stop at a mix of depths";
        measure(std::string("linear_precision_max_error_") + toString(f), maxErr);
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Continuity across every change of depth, beside empty cells too.

double code(double linear) { return 255.0 * double(linearToSrgb(float(std::clamp(linear, 0.0, 1.0)))); }

struct ContinuityFigures {
    int points = 0, besideEmpty = 0;
    int trilinearPoints = 0;  ///< where the 2×2×2 nearest cells have colour on both sides
    /// Across the face at eps = 1e-4, in 8-bit sRGB code values, largest over the channels.
    double maxJumpBSpline = 0.0, maxJumpTrilinear = 0.0, meanJumpTrilinear = 0.0;
};

// Points on cell faces at random depths next to random leaves; those where the look-up's
// stopping depth changes across the face are checked: the jump shrinks linearly with eps.
ContinuityFigures checkContinuity(const Model& m, const Octree& tree, Filter f, std::mt19937& rng, int candidates) {
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const std::vector<CellCoord> leaves = sortedLeaves(m);
    const RootCube& root = m.root();
    const double unitEps = root.cellEdge(m.maxDepth());
    const double floor = 1e-5;  // float rounding of two different descents
    ContinuityFigures fig;
    for (int s = 0; s < candidates; ++s) {
        const CellCoord leaf = leaves[rng() % leaves.size()];
        const Point lo = root.cellMin(leaf);
        const double e = root.cellEdge(leaf.depth);
        std::uniform_real_distribution<double> u(-0.5, 1.5);
        Point p{lo[0] + u(rng) * e, lo[1] + u(rng) * e, lo[2] + u(rng) * e};
        const int axis = int(rng() % 3);
        const int faceDepth = std::max(1, leaf.depth - 2 + int(rng() % size_t(m.maxDepth() - leaf.depth + 3)));
        const double cells = std::round(root.cellUnits(p[size_t(axis)], axis, faceDepth));
        p[size_t(axis)] = root.origin[size_t(axis)] + std::ldexp(cells, -faceDepth) * root.edge;
        struct Side {
            std::vector<float> value;
            int depth;
            double coverage;
            std::array<double, 4> trilinear;
        };
        const auto side = [&](double eps, int sign) {
            Point q = p;
            q[size_t(axis)] += sign * eps * unitEps;
            Side r{look(sampler, q, f), 0, 0.0, {}};
            const Stencil& st = sampler.lastStencil();
            r.depth = st.depth;
            r.coverage = bsplineFromStencil(st, 0).second;
            for (size_t ch = 0; ch < r.value.size(); ++ch) r.trilinear[ch] = trilinearFromStencil(st, ch);
            return r;
        };
        const Side m4 = side(1e-4, -1), p4 = side(1e-4, +1);
        if (m4.depth == p4.depth || std::isnan(m4.value[0]) || std::isnan(p4.value[0])) continue;
        const Side m3 = side(1e-3, -1), p3 = side(1e-3, +1), m2 = side(1e-2, -1), p2 = side(1e-2, +1);
        ++fig.points;
        fig.besideEmpty += std::min(m4.coverage, p4.coverage) < 1.0 - 1e-6;
        const bool trilinearColour = !std::isnan(m4.trilinear[0]) && !std::isnan(p4.trilinear[0]);
        fig.trilinearPoints += trilinearColour;
        double trilinearJump = 0.0;
        for (size_t ch = 0; ch < m4.value.size(); ++ch) {
            const double j2 = std::fabs(p2.value[ch] - m2.value[ch]), j3 = std::fabs(p3.value[ch] - m3.value[ch]),
                         j4 = std::fabs(p4.value[ch] - m4.value[ch]);
            EXPECT_LE(j3, 0.2 * j2 + floor) << "depths " << m4.depth << "/" << p4.depth << " channel " << ch;
            EXPECT_LE(j4, 0.2 * j3 + floor) << "depths " << m4.depth << "/" << p4.depth << " channel " << ch;
            fig.maxJumpBSpline = std::max(fig.maxJumpBSpline, std::fabs(code(p4.value[ch]) - code(m4.value[ch])));
            if (trilinearColour)
                trilinearJump = std::max(trilinearJump, std::fabs(code(p4.trilinear[ch]) - code(m4.trilinear[ch])));
        }
        fig.maxJumpTrilinear = std::max(fig.maxJumpTrilinear, trilinearJump);
        fig.meanJumpTrilinear += trilinearJump;
    }
    if (fig.trilinearPoints) fig.meanJumpTrilinear /= fig.trilinearPoints;
    return fig;
}

TEST(LookupInvariants, ContinuousAcrossEveryChangeOfDepth) {
    std::mt19937 rng(31);
    // Fully occupied volumes and a shell of leaves with empty cells on both sides, at mixed
    // depths built by refinement, colours a smooth field (or random) stored in 8-bit sRGB.
    Model full(srgb8(), RootCube{{-2.0, -2.0, -2.0}, 4.0}, 7);
    fillDepth(
        full, 3, [](const Point&) { return true; }, [](const CellCoord&, const Point& u) { return smoothField(u); });
    refineRandomly(full, rng, 250, 0.15, 0.85, 3);
    Model fullRandom(srgb8(), RootCube{{-2.0, -2.0, -2.0}, 4.0}, 7);
    fillDepth(
        fullRandom, 4, [](const Point&) { return true; },
        [&](const CellCoord&, const Point&) { return randomColor(rng); });
    refineRandomly(fullRandom, rng, 250, 0.15, 0.85, 3);
    Model shell(srgb8(), RootCube{{0.0, 0.0, 0.0}, 1.0}, 7);
    fillDepth(
        shell, 4,
        [](const Point& u) {
            const double r = std::hypot(u[0] - 0.5, u[1] - 0.5, u[2] - 0.5);
            return r > 0.22 && r < 0.34;
        },
        [](const CellCoord&, const Point& u) { return smoothField(u); });
    refineRandomly(shell, rng, 250, 0.1, 0.9, 3);
    for (const Model* m : {&full, &fullRandom, &shell}) {
        const char* name = m == &full ? "full" : m == &shell ? "shell" : "full_random";
        const Octree tree = buildTree(*m);
        for (Filter f : {Filter::Smooth, Filter::Quartic}) {
            SCOPED_TRACE(std::string(name) + " " + toString(f));
            const ContinuityFigures fig = checkContinuity(*m, tree, f, rng, 8000);
            EXPECT_GT(fig.points, 150) << "points on a change of depth";
            if (m == &shell) {
                EXPECT_GT(fig.besideEmpty, 100) << "points beside empty cells";
            }
            const std::string key = std::string(name) + "_" + toString(f);
            measure("continuity_points_" + key, fig.points);
            measure("continuity_points_beside_empty_" + key, fig.besideEmpty);
            measure("continuity_max_jump_codes_eps1e-4_" + key, fig.maxJumpBSpline);
            // What finishing trilinearly over the same stencils would give (the 2×2×2 cells
            // nearest the point in the 5×5×5 neighbourhood for Quartic).
            measure("trilinear_finish_max_jump_codes_" + key, fig.maxJumpTrilinear);
            measure("trilinear_finish_mean_jump_codes_" + key, fig.meanJumpTrilinear);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Refinement invariance: exact away from empty cells, bounded and measured beside them.

struct RefinementFigures {
    double maxLinear = 0.0, maxCodes = 0.0;
    int points = 0, depthChanged = 0;
};

// Refines `trials` random leaves of m (one at a time, each from m) with the filter's rule and
// compares look-ups around each before and after. Away from empty cells (all children with
// coverage 1) nothing may change. Beside them the look-up is (N + E_c) / (D + E_a) against N / D,
// E the children's added coverage times their colour: a convex combination of the old value
// and the children's colours, so the change is at most the distance to the farthest child.
RefinementFigures checkRefinement(const Model& m, Filter f, std::mt19937& rng, int trials, double lo, double hi,
                                  bool expectFullCoverage) {
    const int n = order(f);
    const Octree before = buildTree(m);
    const OctreeAccess accessBefore(before);
    RefinementFigures fig;
    for (int t = 0, tries = 0; t < trials && tries < 100 * trials; ++tries) {
        const auto leaf = m.leafAt(randomIn(rng, m.root(), lo, hi));
        if (!leaf || leaf->depth >= m.maxDepth()) continue;
        Model refined = m;
        const double least = refined.refine(*leaf, n);
        if (expectFullCoverage) {
            EXPECT_DOUBLE_EQ(least, 1.0) << "a refinement away from empty cells";
        } else if (least >= 1.0) {
            continue;  // only the ones beside empty cells are of interest here
        }
        ++t;
        const Octree after = buildTree(refined);
        const OctreeAccess accessAfter(after);
        Sampler sb(accessBefore), sa(accessAfter);
        std::array<Color, 8> kids;
        for (int c = 0; c < 8; ++c) kids[size_t(c)] = refined.leaves().at(cellKey(leaf->child(c)));
        const Point centre = m.root().cellCenter(*leaf);
        const double e = m.root().cellEdge(leaf->depth);
        std::uniform_real_distribution<double> u(-2.5, 2.5);
        for (int s = 0; s < 60; ++s) {
            const Point p{centre[0] + u(rng) * e, centre[1] + u(rng) * e, centre[2] + u(rng) * e};
            const std::vector<float> a = look(sb, p, f), b = look(sa, p, f);
            fig.depthChanged += sb.lastStencil().depth != sa.lastStencil().depth;
            for (size_t ch = 0; ch < a.size(); ++ch) {
                EXPECT_EQ(std::isnan(a[ch]), std::isnan(b[ch])) << "colour appeared or vanished";
                if (std::isnan(a[ch]) != std::isnan(b[ch])) return fig;
                if (std::isnan(a[ch])) continue;
                const double change = std::fabs(double(b[ch]) - a[ch]);
                double bound = 0.0;
                if (least < 1.0)
                    for (const Color& k : kids) bound = std::max(bound, std::fabs(k[ch] - a[ch]));
                EXPECT_LE(change, bound + 2e-5) << "channel " << ch << " children's least coverage " << least;
                if (change > bound + 2e-5) return fig;
                fig.maxLinear = std::max(fig.maxLinear, change);
                fig.maxCodes = std::max(fig.maxCodes, std::fabs(code(b[ch]) - code(a[ch])));
                ++fig.points;
            }
        }
    }
    return fig;
}

TEST(LookupInvariants, RefinementChangesNoLookupAwayFromEmptyCells) {
    std::mt19937 rng(41);
    Model m(f32(3), RootCube{{1.0, 2.0, 3.0}, 0.5}, 7);
    fillDepth(
        m, 4, [](const Point&) { return true; }, [&](const CellCoord&, const Point&) { return randomColor(rng); });
    refineRandomly(m, rng, 300, 0.25, 0.75, 3);
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        // Four cells of depth 4 from the faces: no child of the refined leaf sees an empty cell.
        const RefinementFigures fig = checkRefinement(m, f, rng, 15, 0.3, 0.7, true);
        EXPECT_GT(fig.depthChanged, 20) << "the refinement moved the stopping depth";
        measure(std::string("refinement_full_max_change_") + toString(f), fig.maxLinear);
    }
}

TEST(LookupInvariants, RefinementBesideEmptyCellsIsBoundedAndMeasured) {
    std::mt19937 rng(43);
    const auto inShell = [](const Point& u) {
        const double r = std::hypot(u[0] - 0.5, u[1] - 0.5, u[2] - 0.5);
        return r > 0.22 && r < 0.34;
    };
    for (const bool smooth : {true, false}) {
        Model m(f32(3), RootCube{{0.0, 0.0, 0.0}, 1.0}, 7);
        fillDepth(m, 4, inShell,
                  [&](const CellCoord&, const Point& u) { return smooth ? smoothField(u) : randomColor(rng); });
        refineRandomly(m, rng, 150, 0.1, 0.9, 3);
        for (Filter f : {Filter::Smooth, Filter::Quartic}) {
            SCOPED_TRACE(std::string(smooth ? "smooth field " : "random colours ") + toString(f));
            const RefinementFigures fig = checkRefinement(m, f, rng, 30, 0.1, 0.9, false);
            EXPECT_GT(fig.points, 1000);
            const std::string key = std::string(smooth ? "smooth_" : "random_") + toString(f);
            measure("refinement_beside_empty_max_change_srgb8_codes_" + key, fig.maxCodes);
            measure("refinement_beside_empty_max_change_linear8_codes_" + key, 255.0 * fig.maxLinear);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The cache, batches, points outside the cube.

// u8 sRGB leaves of random colours at `depth` where the unit cube's centred
// shell between radii r0 and r1 is, in a tree of maxDepth levels.
Model randomShell(std::mt19937& rng, int maxDepth, int depth, double r0, double r1) {
    Model m(srgb8(), RootCube{{-0.5, -0.5, -0.5}, 1.0}, maxDepth);
    fillDepth(
        m, depth,
        [&](const Point& u) {
            const double r = std::hypot(u[0] - 0.5, u[1] - 0.5, u[2] - 0.5);
            return r > r0 && r < r1;
        },
        [&](const CellCoord&, const Point&) { return randomColor(rng); });
    return m;
}

Model shellModel(std::mt19937& rng) {
    Model m = randomShell(rng, 7, 4, 0.2, 0.3);
    refineRandomly(m, rng, 200, 0.0, 1.0, 3);
    return m;
}

// A renderer-like walk: small steps near the surface, a jump now and then.
std::vector<Point> coherentWalk(std::mt19937& rng, const Model& m, size_t count) {
    const std::vector<CellCoord> leaves = sortedLeaves(m);
    const double step = m.root().cellEdge(m.maxDepth()) * 0.3;
    std::normal_distribution<double> g(0.0, step);
    std::vector<Point> pts;
    Point p{};
    for (size_t s = 0; s < count; ++s) {
        if (s % 500 == 0) p = m.root().cellCenter(leaves[rng() % leaves.size()]);
        for (double& c : p) c += g(rng);
        pts.push_back(p);
    }
    return pts;
}

TEST(LookupInvariants, CoherentLookupsEqualFreshDescentsBitForBit) {
    std::mt19937 rng(51);
    const Model m = shellModel(rng);
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    const std::vector<Point> walk = coherentWalk(rng, m, 3000);
    for (Filter f : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        Sampler cached(access);
        uint64_t freshComputed = 0;
        for (const Point& p : walk) {
            Sampler fresh(access);
            const std::vector<float> a = look(cached, p, f), b = look(fresh, p, f);
            ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0)
                << "at " << p[0] << " " << p[1] << " " << p[2];
            EXPECT_EQ(fresh.stats().levelsReused, 0u);
            freshComputed += fresh.stats().levelsComputed;
        }
        EXPECT_EQ(cached.stats().lookups, walk.size());
        if (f == Filter::Nearest) continue;
        // The walk reuses levels and so builds fewer than fresh descents do.
        EXPECT_GT(cached.stats().levelsReused, cached.stats().levelsComputed);
        EXPECT_LT(cached.stats().levelsComputed * 2, freshComputed);
        measure(std::string("coherent_levels_computed_per_lookup_") + toString(f),
                double(cached.stats().levelsComputed) / double(walk.size()));
        measure(std::string("fresh_levels_computed_per_lookup_") + toString(f),
                double(freshComputed) / double(walk.size()));
        // reset() forgets: the next look-up reuses nothing.
        const uint64_t reused = cached.stats().levelsReused;
        cached.reset();
        look(cached, walk.back(), f);
        EXPECT_EQ(cached.stats().levelsReused, reused);
    }
}

// One Sampler asked with a different filter from point to point answers as fresh ones do.
TEST(LookupInvariants, CoherentLookupsWithMixedFiltersEqualFreshDescents) {
    std::mt19937 rng(53);
    const Model m = shellModel(rng);
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    const std::vector<Point> walk = coherentWalk(rng, m, 3000);
    const Filter filters[] = {Filter::Nearest, Filter::Smooth, Filter::Quartic};
    Sampler cached(access);
    for (const Point& p : walk) {
        const Filter f = filters[rng() % 3];
        Sampler fresh(access);
        const std::vector<float> a = look(cached, p, f), b = look(fresh, p, f);
        ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0)
            << toString(f) << " at " << p[0] << " " << p[1] << " " << p[2];
    }
}

TEST(LookupInvariants, BatchEqualsSingleLookupsForAnyThreadCount) {
    std::mt19937 rng(61);
    const Model m = shellModel(rng);
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    std::vector<Point> pts = coherentWalk(rng, m, 4000);
    for (int s = 0; s < 1000; ++s) pts.push_back(randomIn(rng, m.root(), -0.1, 1.1));
    pts.push_back({kNaN, 0.0, 0.0});
    std::vector<double> xyz;
    for (const Point& p : pts) xyz.insert(xyz.end(), p.begin(), p.end());
    const size_t ch = tree.layout().channels;
    for (Filter f : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        SCOPED_TRACE(toString(f));
        std::vector<float> single(pts.size() * ch);
        Sampler sampler(access);
        for (size_t i = 0; i < pts.size(); ++i) ASSERT_TRUE(sampler.sample(pts[i], f, &single[i * ch]));
        for (int threads : {1, 2}) {
            for (size_t perTask : {size_t(37), size_t(4096)}) {
                std::vector<float> batch(pts.size() * ch, -1.0f);
                Status st;
                tbb::task_arena arena(threads);
                arena.execute([&] {
                    BatchOptions o;
                    o.pointsPerTask = perTask;
                    st = sampleBatch(access, xyz.data(), pts.size(), f, batch.data(), o);
                });
                ASSERT_TRUE(st) << st.message();
                EXPECT_EQ(std::memcmp(batch.data(), single.data(), batch.size() * sizeof(float)), 0)
                    << threads << " threads, " << perTask << " points per task";
            }
        }
    }
}

TEST(LookupInvariants, PointsOutsideTheRootCubeHaveNoColour) {
    std::mt19937 rng(71);
    Model m(f32(2), RootCube{{-1.0, -1.0, -1.0}, 2.0}, 5);
    fillDepth(
        m, 3, [](const Point&) { return true; }, [&](const CellCoord&, const Point&) { return randomColor(rng); });
    const Octree tree = buildTree(m);
    const OctreeAccess access(tree);
    Sampler sampler(access);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<Point> outside = {{-1.0 - 1e-9, 0, 0}, {1.0 + 1e-9, 0, 0}, {0, -1.5, 0}, {0, 0, 7.0},
                                  {inf, 0, 0},         {0, -inf, 0},       {0, 0, kNaN}, {1e300, 1e300, 1e300}};
    // Random points beyond one face, anywhere along the others.
    for (int s = 0; s < 200; ++s) {
        Point p = randomIn(rng, m.root(), 0.0, 1.0);
        const double beyond = 1e-6 + 0.01 * double(rng() % 100);
        p[rng() % 3] = rng() % 2 ? -1.0 - beyond : 1.0 + beyond;
        outside.push_back(p);
    }
    for (Filter f : {Filter::Nearest, Filter::Smooth, Filter::Quartic})
        for (const Point& p : outside) {
            const std::vector<float> v = look(sampler, p, f);
            for (float x : v) EXPECT_TRUE(std::isnan(x)) << toString(f) << " at " << p[0] << " " << p[1] << " " << p[2];
        }
    // Just inside, a fully occupied texture has colour everywhere.
    for (Filter f : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        const std::vector<float> v = look(sampler, {-1.0 + 1e-9, 0.999999, 0.0}, f);
        for (float x : v) EXPECT_FALSE(std::isnan(x)) << toString(f);
    }
}

// The same texture seen without its "every leaf at one depth" promise takes
// the general descent: the shortcut must give the same bits, on a coherent
// walk (its own cache) and point by point.
// A texture as another, its info changed: a shortcut's promise taken away, so
// that look-ups take the general descent.
class WithInfo final : public TextureAccess {
public:
    template <typename Change>
    WithInfo(const TextureAccess& inner, Change change) : m_inner(inner), m_info(inner.info()) {
        change(m_info);
    }
    const TextureInfo& info() const override { return m_info; }
    std::unique_ptr<NodeSession> newSession() const override { return m_inner.newSession(); }

private:
    const TextureAccess& m_inner;
    TextureInfo m_info;
};

TEST(LookupInvariants, UniformDepthShortcutEqualsTheGeneralDescentBitForBit) {
    std::mt19937 rng(73);
    const Model m = randomShell(rng, 6, 6, 0.3, 0.33);
    const Octree tree = buildTree(m);
    const OctreeAccess shortcut(tree);
    ASSERT_EQ(shortcut.info().leafDepth, 6);
    ASSERT_FALSE(shortcut.info().hasHeldValues);
    const WithInfo general(shortcut, [](TextureInfo& i) { i.leafDepth = -1; });
    const std::vector<Point> walk = coherentWalk(rng, m, 4000);
    size_t coloured = 0;
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        Sampler a(shortcut), b(general);
        for (const Point& p : walk) {
            const std::vector<float> x = look(a, p, f), y = look(b, p, f);
            ASSERT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0)
                << toString(f) << " at " << p[0] << " " << p[1] << " " << p[2];
            coloured += !std::isnan(x[0]);
        }
        EXPECT_GT(a.stats().levelsReused, a.stats().levelsComputed);
    }
    EXPECT_GT(coloured, walk.size());  // most of the walk is near the surface
}

// A shell whose colour begins at depth 6 (leaves at 6, 7 and 8, held values on
// the refined leaves' nodes), u8 sRGB: the look-ups above depth 5 take the
// ancestor boxes (TextureInfo::colourDepth).
Model deepColourModel(std::mt19937& rng) {
    Model m = randomShell(rng, 8, 6, 0.3, 0.33);
    refineRandomly(m, rng, 400, 0.0, 1.0, 3);
    refineRandomly(m, rng, 400, 0.0, 1.0, 5);
    return m;
}

// The deep-colour shell's tree and 200k points: 100k of a renderer-like walk,
// then 100k uniform in the shell's box.
struct DeepColour {
    std::mt19937 rng{79};
    Model model = deepColourModel(rng);
    Octree tree = buildTree(model);
    std::vector<Point> points = walkThenUniform();

    std::vector<Point> walkThenUniform() {
        std::vector<Point> p = coherentWalk(rng, model, 100000);
        for (int n = 0; n < 100000; ++n) p.push_back(randomIn(rng, model.root(), 0.15, 0.85));
        return p;
    }
};

TEST(LookupInvariants, ColourDepthShortcutEqualsTheGeneralDescentBitForBit) {
    const DeepColour deep;
    const OctreeAccess shortcut(deep.tree);
    ASSERT_EQ(shortcut.info().colourDepth, 6);
    ASSERT_TRUE(shortcut.info().hasHeldValues);
    ASSERT_EQ(shortcut.info().leafDepth, -1);
    const WithInfo general(shortcut, [](TextureInfo& i) { i.colourDepth = 0; });
    const std::vector<Point>& points = deep.points;
    for (Filter f : {Filter::Smooth, Filter::Quartic}) {
        Sampler a(shortcut), b(general);
        size_t coloured = 0;
        for (const Point& p : points) {
            const std::vector<float> x = look(a, p, f), y = look(b, p, f);
            ASSERT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0)
                << toString(f) << " at " << p[0] << " " << p[1] << " " << p[2];
            coloured += !std::isnan(x[0]);
        }
        EXPECT_GT(coloured, points.size() / 4);
        EXPECT_GT(a.stats().levelsReused, 0u);
    }
}

// FNV-1a over the bits of every look-up (NaN written as one pattern).
uint64_t lookupDigest(const TextureAccess& texture, const std::vector<Point>& points, Filter f) {
    Sampler s(texture);
    uint64_t h = 1469598103934665603ull;
    for (const Point& p : points) {
        for (float v : look(s, p, f)) {
            uint32_t bits = 0x7fc00000u;
            if (!std::isnan(v)) std::memcpy(&bits, &v, 4);
            for (int b = 0; b < 4; ++b) h = (h ^ ((bits >> (8 * b)) & 0xffu)) * 1099511628211ull;
        }
    }
    return h;
}

// The look-ups of the deep-colour shell at its 200k points, as octex 0.1.0
// computed them before the descent's speed-ups of issue 17 (recorded at
// commit a8db016): an optimisation of the look-up changes no bit.
TEST(LookupInvariants, LookupsAreTheValuesRecordedBeforeTheSpeedUps) {
    const DeepColour deep;
    const OctreeAccess access(deep.tree);
    const std::vector<Point>& points = deep.points;
    EXPECT_EQ(lookupDigest(access, points, Filter::Smooth), 9237324323591998233ull);
    EXPECT_EQ(lookupDigest(access, points, Filter::Quartic), 7116658832578138579ull);
    EXPECT_EQ(lookupDigest(access, points, Filter::Nearest), 16627240572951169049ull);
}

}  // namespace
}  // namespace octex
