// The procedural sphere-shell texture: exactly the cells the sphere meets, each with its colour.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "octex/procedural.h"

namespace octex {
namespace {

// Whether the closed box of `cell` meets the unit sphere: nearest point inside, farthest outside.
bool boxMeetsUnitSphere(const RootCube& root, const CellCoord& cell) {
    const auto lo = root.cellMin(cell);
    const double e = root.cellEdge(cell.depth);
    double near2 = 0, far2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double l = lo[size_t(a)], h = l + e;
        const double n = l > 0 ? l : (h < 0 ? -h : 0);
        const double f = std::max(std::abs(l), std::abs(h));
        near2 += n * n;
        far2 += f * f;
    }
    return near2 <= 1.0 && far2 >= 1.0;
}

TEST(SphereShell, HoldsExactlyTheCellsTheSphereMeets) {
    for (int depth : {1, 2, 3, 5, 6}) {
        auto tree = makeSphereShellTexture(depth);
        ASSERT_TRUE(tree) << tree.status().message();
        std::set<uint64_t> leaves;
        struct Collect {
            std::set<uint64_t>& keys;
            const Octree& t;
            void node(Octree::NodeIndex, const CellCoord&) {}
            void leaf(Octree::NodeIndex, int, const CellCoord& c, const uint8_t* v) {
                keys.insert(cellKey(c));
                uint8_t expected[3];
                encodeValue(t.layout(), sphereShellColor(t.root().cellCenter(c)).data(), expected);
                EXPECT_EQ(v[0], expected[0]);
                EXPECT_EQ(v[1], expected[1]);
                EXPECT_EQ(v[2], expected[2]);
            }
        };
        tree->visitDepthFirst(Collect{leaves, *tree});
        const uint32_t n = 1u << depth;
        size_t expected = 0;
        for (uint32_t i = 0; i < n; ++i)
            for (uint32_t j = 0; j < n; ++j)
                for (uint32_t k = 0; k < n; ++k) {
                    const CellCoord c{depth, i, j, k};
                    const bool meets = boxMeetsUnitSphere(tree->root(), c);
                    expected += meets;
                    EXPECT_EQ(meets, leaves.count(cellKey(c)) == 1) << depth << ": " << i << " " << j << " " << k;
                }
        EXPECT_EQ(leaves.size(), expected);
    }
}

TEST(SphereShell, NormalFlagsPointOutwardAndTheCubeFitsTheSphere) {
    auto tree = makeSphereShellTexture(4);
    ASSERT_TRUE(tree);
    EXPECT_EQ(tree->normalFlags(Octree::kRoot), kNormalAll);
    // The +x half of the root holds no -x normals.
    for (int c = 1; c < 8; c += 2) {
        ASSERT_TRUE(tree->interiorMask(Octree::kRoot) >> c & 1);
        EXPECT_FALSE(tree->normalFlags(tree->childNode(Octree::kRoot, c)) & kNormalNegX);
    }
    EXPECT_NEAR(tree->root().edge, 2.0 / (1.0 - 2.0 / 16.0), 1e-12);
}

TEST(SphereShell, RejectsDepthsOutOfRange) {
    EXPECT_EQ(makeSphereShellTexture(0).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(makeSphereShellTexture(kMaxDepth + 1).status().code(), Errc::InvalidArgument);
}

}  // namespace
}  // namespace octex
