// Merging paint (blend.h): the blend modes' table, paint of alpha 0 changing
// nothing, a wash over fine detail keeping the detail (paper §4.2), fine
// paint raising the resolution only where it is, held values under paint, and
// another texture as paint.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "octex/blend.h"
#include "octex/lookup.h"
#include "octex/tree_edit.h"

namespace octex {
namespace {

using V3 = std::array<double, 3>;
using Kind = Octree::Location::Kind;

const ChannelLayout kLinear{3, SampleType::F32, ColorSpace::Linear, Role::Other, false};
const ChannelLayout kLinearAlpha{4, SampleType::F32, ColorSpace::Linear, Role::Other, true};

Octree valueOf(Result<Octree> r) {
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return std::move(r).value();
}

LeafSample leafOf(const ChannelLayout& layout, const CellCoord& cell, const std::array<float, 4>& value) {
    LeafSample s;
    s.cell = cell;
    encodeValue(layout, value.data(), s.value.data());
    return s;
}

// Premultiplied paint of straight colour `rgb` and alpha `a`.
std::array<float, 4> paintOf(const std::array<float, 3>& rgb, float a) {
    return {rgb[0] * a, rgb[1] * a, rgb[2] * a, a};
}

// A slab of cells at `depth`: all i, j, and k in [k0, k0 + layers).
std::vector<CellCoord> slab(int depth, uint32_t k0, uint32_t layers) {
    std::vector<CellCoord> out;
    const uint32_t n = 1u << depth;
    for (uint32_t k = k0; k < k0 + layers; ++k)
        for (uint32_t j = 0; j < n; ++j)
            for (uint32_t i = 0; i < n; ++i) out.push_back({depth, i, j, k});
    return out;
}

Octree treeOf(const ChannelLayout& layout, int maxDepth, const std::vector<CellCoord>& cells,
              const std::function<std::array<float, 4>(const CellCoord&)>& value) {
    std::vector<LeafSample> leaves;
    for (const CellCoord& c : cells) leaves.push_back(leafOf(layout, c, value(c)));
    return valueOf(buildOctree(layout, RootCube{}, maxDepth, leaves));
}

std::array<float, 4> leafValue(const Octree& t, const CellCoord& cell) {
    const Octree::Location at = t.locate(cell);
    EXPECT_EQ(at.kind, Kind::Leaf);
    EXPECT_EQ(at.cell, cell);
    std::array<float, 4> v{};
    if (at.kind == Kind::Leaf) decodeValue(t.layout(), t.leafValue(at.node, at.child), v.data());
    return v;
}

// Blending one uniform texture cell with one uniform paint cell: the table of blend.h.
TEST(Blend, ModesFollowTheTable) {
    const std::array<float, 3> x{0.2f, 0.5f, 0.8f}, p{0.9f, 0.1f, 0.4f};
    const float A = 0.6f, a = 0.3f, opacity = 0.5f, e = a * opacity;
    const CellCoord cell{2, 1, 1, 1};
    const Octree texture = treeOf(kLinearAlpha, 2, {cell}, [&](const CellCoord&) {
        return std::array<float, 4>{x[0], x[1], x[2], A};
    });
    const Octree paint = treeOf(paintLayout(), 2, {cell}, [&](const CellCoord&) { return paintOf(p, a); });
    struct Expected {
        BlendMode mode;
        std::array<float, 4> value;
    };
    const Expected table[] = {
        {BlendMode::Over,
         {e * p[0] + (1 - e) * x[0], e * p[1] + (1 - e) * x[1], e * p[2] + (1 - e) * x[2], e + (1 - e) * A}},
        {BlendMode::Multiply, {x[0] * (1 - e + e * p[0]), x[1] * (1 - e + e * p[1]), x[2] * (1 - e + e * p[2]), A}},
        {BlendMode::Add, {x[0] + e * p[0], x[1] + e * p[1], x[2] + e * p[2], A}},
        {BlendMode::Replace, {p[0], p[1], p[2], e}},
        {BlendMode::Erase, {x[0], x[1], x[2], (1 - e) * A}},
    };
    for (const Expected& want : table) {
        BlendOptions options;
        options.mode = want.mode;
        options.opacity = opacity;
        BlendReport report;
        const Octree out = valueOf(blendPaint(texture, paint, options, &report));
        const std::array<float, 4> got = leafValue(out, cell);
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(got[size_t(c)], want.value[size_t(c)], 1e-6) << toString(want.mode) << c;
        EXPECT_EQ(report.blended, 1u) << toString(want.mode);
    }
}

TEST(Blend, ModeNamesRoundTrip) {
    for (BlendMode m : {BlendMode::Over, BlendMode::Multiply, BlendMode::Add, BlendMode::Replace, BlendMode::Erase})
        EXPECT_EQ(*parseBlendMode(toString(m)), m);
    EXPECT_FALSE(parseBlendMode("screen").isOk());
}

// Paint of alpha 0, or any paint at opacity 0, changes no leaf in any mode.
TEST(Blend, TransparentPaintChangesNothing) {
    const std::vector<CellCoord> cells = slab(3, 2, 2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Octree texture = treeOf(kLinear, 3, cells, [&](const CellCoord&) {
        return std::array<float, 4>{u(rng), u(rng), u(rng), 0};
    });
    for (const float alpha : {0.0f, 1.0f}) {
        const Octree paint = treeOf(paintLayout(), 3, cells, [&](const CellCoord&) {
            return paintOf({1, 0, 0}, alpha);
        });
        for (BlendMode m :
             {BlendMode::Over, BlendMode::Multiply, BlendMode::Add, BlendMode::Replace, BlendMode::Erase}) {
            BlendOptions options;
            options.mode = m;
            options.opacity = alpha > 0.0f ? 0.0 : 1.0;
            EXPECT_EQ(valueOf(blendPaint(texture, paint, options)), texture) << toString(m) << " alpha " << alpha;
        }
    }
}

// Erase without an alpha channel removes the leaves under opaque paint; paint
// where the texture has nothing makes leaves in Over only where it is opaque enough.
TEST(Blend, EraseRemovesAndOverAddsLeaves) {
    const CellCoord kept{3, 1, 1, 1}, erased{3, 2, 1, 1}, fresh{3, 5, 5, 5}, faint{3, 6, 5, 5};
    const Octree texture = treeOf(kLinear, 3, {kept, erased}, [](const CellCoord&) {
        return std::array<float, 4>{0.5f, 0.5f, 0.5f, 0};
    });
    const Octree paint = treeOf(paintLayout(), 3, {erased, fresh, faint}, [&](const CellCoord& c) {
        return paintOf({1, 0, 0}, c == faint ? 0.4f : 1.0f);
    });
    BlendOptions erase;
    erase.mode = BlendMode::Erase;
    const Octree e = valueOf(blendPaint(texture, paint, erase));
    EXPECT_EQ(e.locate(kept).kind, Kind::Leaf);
    EXPECT_EQ(e.locate(erased).kind, Kind::Empty);
    EXPECT_EQ(e.locate(fresh).kind, Kind::Empty);
    const Octree o = valueOf(blendPaint(texture, paint, {}));
    EXPECT_EQ(o.locate(fresh).kind, Kind::Leaf);
    EXPECT_EQ(o.locate(faint).kind, Kind::Empty);  // alpha 0.4 < kNewLeafAlpha, no alpha channel
    EXPECT_NEAR(leafValue(o, fresh)[0], 1.0f, 1e-6);
}

// §4.2: a 50% wash at a coarse depth over fine detail keeps the detail,
// scaled by 1 − a: the high-frequency energy (the leaves' deviation from the
// mean of their coarse cell) becomes (1 − a)² of what it was.
TEST(Blend, WashOverDetailKeepsTheDetail) {
    const int fine = 6, coarse = 3;
    const std::vector<CellCoord> cells = slab(fine, 20, 2);
    const auto checker = [](const CellCoord& c) {
        const float v = ((c.i + c.j + c.k) & 1u) ? 0.8f : 0.2f;
        return std::array<float, 4>{v, 0.5f * v, 0.3f, 0};
    };
    const Octree texture = treeOf(kLinear, fine, cells, checker);
    std::vector<CellCoord> washCells;
    for (const CellCoord& c : slab(coarse, 2, 1)) washCells.push_back(c);
    const float a = 0.5f;
    const Octree wash = treeOf(paintLayout(), coarse, washCells, [&](const CellCoord&) {
        return paintOf({0.1f, 0.6f, 0.9f}, a);
    });
    BlendReport report;
    const Octree out = valueOf(blendPaint(texture, wash, {}, &report));
    EXPECT_GT(report.paintRefined, 0u);
    EXPECT_EQ(report.textureRefined, 0u);
    // (The wash also makes leaves in the empty cells it covers: culling with
    // the surface removes them, cull.h.)
    EXPECT_EQ(out.leafCount(), texture.leafCount() + report.added);
    // Energy of the deviation between horizontal neighbours, away from the slab's sides.
    double before = 0.0, after = 0.0;
    const uint32_t n = 1u << fine;
    for (uint32_t j = 8; j < n - 8; ++j)
        for (uint32_t i = 8; i < n - 9; ++i) {
            const CellCoord c{fine, i, j, 20}, d{fine, i + 1, j, 20};
            for (int ch = 0; ch < 3; ++ch) {
                before += std::pow(double(leafValue(texture, c)[size_t(ch)] - leafValue(texture, d)[size_t(ch)]), 2);
                after += std::pow(double(leafValue(out, c)[size_t(ch)] - leafValue(out, d)[size_t(ch)]), 2);
            }
        }
    ASSERT_GT(before, 0.0);
    EXPECT_NEAR(after / before, (1.0 - a) * (1.0 - a), 0.02);  // the wash is uniform: only its edges add energy
}

// Fine paint over a low-resolution texture raises the resolution under the
// paint and its boundary only: every leaf deeper than the texture's lies in a
// texture cell that held paint or its boundary ring, and the other texture
// leaves are as they were.
TEST(Blend, FinePaintRaisesResolutionOnlyWhereItIs) {
    const int low = 3, high = 6;
    const std::vector<CellCoord> cells = slab(low, 2, 1);
    const Octree texture = treeOf(kLinear, high, cells, [](const CellCoord& c) {
        return std::array<float, 4>{0.1f * c.i, 0.1f * c.j, 0.5f, 0};
    });
    std::vector<CellCoord> strokes;  // a small square of fine paint in the middle of the slab
    for (uint32_t j = 28; j < 34; ++j)
        for (uint32_t i = 28; i < 34; ++i) strokes.push_back({high, i, j, 2 * 8 + 3});
    const Octree paint = treeOf(paintLayout(), high, strokes, [](const CellCoord&) {
        return paintOf({1, 0, 0}, 1.0f);
    });
    BlendReport report;
    const Octree out = valueOf(blendPaint(texture, paint, {}, &report));
    EXPECT_GT(report.textureRefined, 0u);
    // The texture cells at `low` that the paint or its ring (one fine cell around it) reaches.
    std::vector<CellCoord> reached;
    for (const CellCoord& s : strokes)
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di)
                for (int dk = -1; dk <= 1; ++dk) {
                    const CellCoord ring{high, uint32_t(int(s.i) + di), uint32_t(int(s.j) + dj),
                                         uint32_t(int(s.k) + dk)};
                    reached.push_back(ring.ancestor(low));
                }
    const auto isReached = [&](const CellCoord& c) {
        for (const CellCoord& r : reached)
            if (r == c) return true;
        return false;
    };
    uint64_t deep = 0;
    for (const LeafSample& s : collectLeaves(out)) {
        if (s.cell.depth == low) {
            EXPECT_FALSE(isReached(s.cell));
            EXPECT_EQ(leafValue(out, s.cell), leafValue(texture, s.cell));
        } else {
            ++deep;
            EXPECT_TRUE(isReached(s.cell.ancestor(low))) << s.cell.depth << " " << s.cell.i << " " << s.cell.j;
        }
    }
    EXPECT_GT(deep, strokes.size());
    for (const CellCoord& s : strokes) EXPECT_NEAR(leafValue(out, s)[0], 1.0f, 1e-6);
}

// Refinement under transparent paint three levels deeper changes no look-up
// (a texture covering the whole cube, so no refined cell is beside an empty one).
TEST(Blend, RefiningUnderTransparentPaintKeepsLookups) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<CellCoord> all;
    for (uint32_t k = 0; k < 4; ++k)
        for (uint32_t j = 0; j < 4; ++j)
            for (uint32_t i = 0; i < 4; ++i) all.push_back({2, i, j, k});
    const Octree texture = treeOf(kLinear, 5, all, [&](const CellCoord&) {
        return std::array<float, 4>{u(rng), u(rng), u(rng), 0};
    });
    std::vector<CellCoord> clear;
    for (uint32_t k = 12; k < 20; ++k)
        for (uint32_t j = 12; j < 20; ++j) clear.push_back({5, 14, j, k});
    const Octree paint = treeOf(paintLayout(), 5, clear, [](const CellCoord&) { return paintOf({1, 1, 1}, 0.0f); });
    BlendReport report;
    const Octree out = valueOf(blendPaint(texture, paint, {}, &report));
    EXPECT_GT(report.textureRefined, 0u);
    EXPECT_GT(out.leafCount(), texture.leafCount());
    const OctreeAccess before(texture), after(out);
    Sampler a(before), b(after);
    std::mt19937 pick(11);
    std::uniform_real_distribution<double> in(0.40, 0.60);
    for (int n = 0; n < 2000; ++n) {
        const V3 p{in(pick), in(pick), in(pick)};
        float va[4], vb[4];
        ASSERT_TRUE(a.sample(p, Filter::Smooth, va).isOk());
        ASSERT_TRUE(b.sample(p, Filter::Smooth, vb).isOk());
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(va[c], vb[c], 2e-6) << n;
    }
}

// A held value (a node's colour at its level) under opaque paint takes the paint.
TEST(Blend, HeldValuesUnderPaintAreBlended) {
    std::vector<CellCoord> cells;
    for (int c = 0; c < 8; ++c) cells.push_back(CellCoord{2, 1, 1, 1}.child(c));
    Octree texture = treeOf(kLinear, 3, cells, [](const CellCoord&) {
        return std::array<float, 4>{0.2f, 0.2f, 0.2f, 0};
    });
    uint8_t held[16];
    const float grey[3] = {0.2f, 0.2f, 0.2f};
    encodeValue(kLinear, grey, held);
    texture.setHeldValue(texture.locate(CellCoord{2, 1, 1, 1}).node, held);
    const Octree paint = treeOf(paintLayout(), 3, {CellCoord{2, 1, 1, 1}}, [](const CellCoord&) {
        return paintOf({0, 1, 0}, 1.0f);
    });
    BlendReport report;
    const Octree out = valueOf(blendPaint(texture, paint, {}, &report));
    EXPECT_EQ(report.heldBlended, 1u);
    const Octree::Location node = out.locate(CellCoord{2, 1, 1, 1});
    ASSERT_EQ(node.kind, Kind::Node);
    float v[3];
    decodeValue(kLinear, out.heldValue(node.node), v);
    EXPECT_NEAR(v[1], 1.0f, 1e-6);
}

// Another texture as paint: replacing a texture with itself changes no leaf;
// its values are premultiplied by its alpha.
TEST(Blend, TextureAsPaint) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Octree texture = treeOf(kLinearAlpha, 4, slab(3, 1, 2), [&](const CellCoord&) {
        return std::array<float, 4>{u(rng), u(rng), u(rng), 1.0f};
    });
    const Octree paint = valueOf(textureAsPaint(texture));
    EXPECT_EQ(paint.layout(), paintLayout());
    EXPECT_EQ(paint.leafCount(), texture.leafCount());
    BlendOptions replace;
    replace.mode = BlendMode::Replace;
    EXPECT_EQ(valueOf(blendPaint(texture, paint, replace)), texture);
}

TEST(Blend, RefusesMismatchedInputs) {
    const Octree texture = treeOf(kLinear, 3, {CellCoord{3, 1, 1, 1}}, [](const CellCoord&) {
        return std::array<float, 4>{0.5f, 0.5f, 0.5f, 0};
    });
    EXPECT_FALSE(blendPaint(texture, texture).isOk());  // not in the paint layout
    const Octree paint(paintLayout(), RootCube{{1.0, 0.0, 0.0}, 1.0}, 3);
    EXPECT_FALSE(blendPaint(texture, paint).isOk());  // another root cube
    BlendOptions bad;
    bad.opacity = 1.5;
    EXPECT_FALSE(blendPaint(texture, Octree(paintLayout(), RootCube{}, 3), bad).isOk());
}

}  // namespace
}  // namespace octex
