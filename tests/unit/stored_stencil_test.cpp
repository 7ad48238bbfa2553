// SmoothStoredStencil (lookup.h): on random mixed-depth trees with held values and empty cells, the
// stencil applied to the stored values is the Smooth look-up, within float rounding, and has no colour
// exactly where the look-up has none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "lookup_reference.h"
#include "octex/lookup.h"
#include "octex/octree.h"

namespace octex {
namespace {

using Point = std::array<double, 3>;
using ref::Color;
using ref::Model;

Point randomIn(std::mt19937& rng, const RootCube& root, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    Point p;
    for (int a = 0; a < 3; ++a) p[size_t(a)] = root.origin[size_t(a)] + root.edge * u(rng);
    return p;
}

Color randomColor(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return {u(rng), u(rng), u(rng), u(rng)};
}

// A shell of leaves at `depth` with random holes, some refined at random (held
// values where a leaf became a node), and random held values on other nodes.
Model randomModel(std::mt19937& rng, const ChannelLayout& layout, int depth, int maxDepth, int refinements) {
    const RootCube root{{-0.5, 1.0, 0.25}, 2.0};
    Model m(layout, root, maxDepth);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const uint32_t n = 1u << depth;
    for (uint32_t k = 0; k < n; ++k)
        for (uint32_t j = 0; j < n; ++j)
            for (uint32_t i = 0; i < n; ++i) {
                const CellCoord c{depth, i, j, k};
                const Point p = root.cellCenter(c);
                const double r =
                    std::hypot((p[0] - root.origin[0]) / root.edge - 0.5, (p[1] - root.origin[1]) / root.edge - 0.5,
                               (p[2] - root.origin[2]) / root.edge - 0.5);
                if (r > 0.2 && r < 0.36 && u(rng) < 0.85) m.addLeaf(c, randomColor(rng));
            }
    for (int done = 0, tries = 0; done < refinements && tries < 50 * refinements; ++tries) {
        const auto leaf = m.leafAt(randomIn(rng, root, 0.1, 0.9));
        if (!leaf || leaf->depth >= maxDepth) continue;
        // Children of random colours (not the rule's), so the held value is not redundant.
        std::array<Color, 8> kids;
        for (Color& c : kids) c = randomColor(rng);
        m.split(*leaf, kids);
        ++done;
    }
    // Held values on some nodes that have none (as holdValuesBesideLeaves and mergeAdaptive give).
    std::vector<uint64_t> bare;
    for (const auto& [key, held] : m.nodes())
        if (!held && cellFromKey(key).depth >= 2) bare.push_back(key);
    std::sort(bare.begin(), bare.end());
    for (uint64_t key : bare)
        if (u(rng) < 0.3) m.setHeld(cellFromKey(key), randomColor(rng));
    return m;
}

// Σ φ x over the decoded stored values.
void applyStencil(const Octree& tree, const std::vector<StoredWeight>& stencil, double* out) {
    const int channels = tree.layout().channels;
    for (int c = 0; c < channels; ++c) out[c] = 0.0;
    for (const StoredWeight& t : stencil) {
        float v[4];
        const uint8_t* stored = t.value < tree.leafCount()
                                    ? tree.leafValue(t.value)
                                    : tree.heldValue(Octree::NodeIndex(t.value - tree.leafCount()));
        ASSERT_NE(stored, nullptr) << "value " << t.value << " is neither a leaf nor a held value";
        decodeValue(tree.layout(), stored, v);
        for (int c = 0; c < channels; ++c) out[c] += t.weight * double(v[c]);
    }
}

void expectStencilIsTheLookup(const Octree& tree, std::mt19937& rng, int points, double lo, double hi,
                              int minColoured) {
    const OctreeAccess access(tree);
    Sampler sampler(access);
    SmoothStoredStencil stencils(tree);
    std::vector<StoredWeight> stencil;
    const int channels = tree.layout().channels;
    int coloured = 0, mixed = 0;
    double worst = 0.0;
    Point last = randomIn(rng, tree.root(), lo, hi);
    for (int s = 0; s < points; ++s) {
        // Half the points near the last one (the cached levels), half anywhere.
        Point p = randomIn(rng, tree.root(), lo, hi);
        if (s % 2 == 1) {
            std::uniform_real_distribution<double> near(-0.01 * tree.root().edge, 0.01 * tree.root().edge);
            for (int a = 0; a < 3; ++a) p[size_t(a)] = last[size_t(a)] + near(rng);
        }
        last = p;
        float got[4];
        ASSERT_TRUE(sampler.sample(p, Filter::Smooth, got).isOk());
        const bool has = stencils.stencil(p, stencil);
        if (std::isnan(got[0])) {
            EXPECT_FALSE(has) << "no colour in the look-up, a stencil of " << stencil.size();
            continue;
        }
        ASSERT_TRUE(has) << "the look-up has colour, the stencil none";
        ++coloured;
        double sum = 0.0;
        bool held = false;
        for (const StoredWeight& t : stencil) {
            EXPECT_GT(t.weight, 0.0);
            sum += t.weight;
            held |= t.value >= tree.leafCount();
        }
        for (size_t t = 1; t < stencil.size(); ++t) EXPECT_LT(stencil[t - 1].value, stencil[t].value);
        EXPECT_NEAR(sum, 1.0, 1e-12);
        mixed += held || stencil.size() > 27;
        double want[4];
        applyStencil(tree, stencil, want);
        for (int c = 0; c < channels; ++c) {
            const double e = std::fabs(want[c] - double(got[c]));
            worst = std::max(worst, e);
            ASSERT_NEAR(want[c], double(got[c]), 1e-5) << "point " << s << " channel " << c;
        }
    }
    std::cout << "[ measure  ] coloured " << coloured << ", with held values or more than 27 values " << mixed
              << ", worst difference " << worst << "\n";
    EXPECT_GT(coloured, minColoured);
    EXPECT_GT(mixed, minColoured / 10);
}

TEST(SmoothStoredStencil, IsTheLookupOnRandomMixedDepthTrees) {
    for (unsigned seed : {3u, 17u, 29u}) {
        SCOPED_TRACE(seed);
        std::mt19937 rng(seed);
        const ChannelLayout layout{3, SampleType::F32, ColorSpace::Linear, Role::Other, false};
        const Model m = randomModel(rng, layout, 4, 7, 200);
        Result<Octree> tree = m.build();
        ASSERT_TRUE(tree.isOk()) << tree.status().message();
        expectStencilIsTheLookup(tree.value(), rng, 4000, 0.05, 0.95, 1000);
    }
}

TEST(SmoothStoredStencil, IsTheLookupOnAnSrgbTree) {
    // sRGB u8: the look-up decodes by table, the test by decodeValue: the same numbers.
    std::mt19937 rng(41);
    const ChannelLayout layout{4, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, true};
    const Model m = randomModel(rng, layout, 3, 6, 60);
    Result<Octree> tree = m.build();
    ASSERT_TRUE(tree.isOk()) << tree.status().message();
    expectStencilIsTheLookup(tree.value(), rng, 4000, 0.0, 1.0, 500);
}

TEST(SmoothStoredStencil, NoColourOutsideTheCube) {
    std::mt19937 rng(5);
    const ChannelLayout layout{3, SampleType::F32, ColorSpace::Linear, Role::Other, false};
    const Model m = randomModel(rng, layout, 3, 5, 10);
    Result<Octree> tree = m.build();
    ASSERT_TRUE(tree.isOk());
    SmoothStoredStencil stencils(tree.value());
    std::vector<StoredWeight> out{{1, 1.0}};
    EXPECT_FALSE(stencils.stencil({-10.0, 0.0, 0.0}, out));
    EXPECT_TRUE(out.empty());
    EXPECT_FALSE(stencils.stencil({std::nan(""), 1.0, 1.0}, out));
}

}  // namespace
}  // namespace octex
