// forEachCellPart: the cells and parts cellHoldsPart gives on every cell of a
// triangle's range, bit for bit, with the triangle clipped once per slab.
#include "octex/triangle_cells.h"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <random>
#include <tuple>

namespace octex {
namespace {

using Key = std::tuple<uint32_t, uint32_t, uint32_t>;

bool samePart(const ClippedPolygon& a, const ClippedPolygon& b) {
    if (a.count != b.count || std::memcmp(&a.area, &b.area, sizeof a.area) != 0) return false;
    for (size_t v = 0; v < a.count; ++v)
        for (int k = 0; k < 3; ++k)
            if (std::memcmp(&a.vertices[v].position[k], &b.vertices[v].position[k], sizeof(double)) != 0 ||
                std::memcmp(&a.vertices[v].bary[k], &b.vertices[v].bary[k], sizeof(double)) != 0)
                return false;
    return true;
}

// Triangles in the cell units of depth 4 (16 cells an edge): random ones, ones
// with corners on the grid (faces and edges along cell boundaries), flat ones
// in a grid plane, slivers and ones reaching outside the cube.
RasterTriangle makeTriangle(std::mt19937& rng, int kind) {
    std::uniform_real_distribution<double> u(-1.0, 17.0), small(-0.7, 0.7);
    std::uniform_int_distribution<int> grid(0, 16);
    RasterTriangle t;
    for (auto& v : t)
        for (auto& c : v) c = u(rng);
    switch (kind % 4) {
        case 1:  // on the grid
            for (auto& v : t)
                for (auto& c : v) c = double(grid(rng));
            break;
        case 2: {  // in the plane z = an integer
            const double z = double(grid(rng));
            for (auto& v : t) v[2] = z;
            break;
        }
        case 3:  // a small sliver
            for (int v = 1; v < 3; ++v)
                for (int c = 0; c < 3; ++c)
                    t[size_t(v)][size_t(c)] = t[0][size_t(c)] + small(rng) * (v == 2 ? 0.01 : 1);
            break;
        default: break;
    }
    return t;
}

TEST(TriangleCells, ForEachCellPartIsCellHoldsPartOnEveryCell) {
    std::mt19937 rng(2026);
    const int depth = 4;
    size_t cells = 0, triangles = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const RasterTriangle tri = makeTriangle(rng, trial);
        const std::optional<CellRange> range = candidateCells(tri, depth);
        if (!range) continue;
        ++triangles;
        std::map<Key, ClippedPolygon> expected;
        for (int64_t i = range->lo[0]; i <= range->hi[0]; ++i)
            for (int64_t j = range->lo[1]; j <= range->hi[1]; ++j)
                for (int64_t k = range->lo[2]; k <= range->hi[2]; ++k) {
                    ClippedPolygon part;
                    const CellCoord cell{depth, uint32_t(i), uint32_t(j), uint32_t(k)};
                    if (cellHoldsPart(tri, cell, &part)) expected[{cell.i, cell.j, cell.k}] = part;
                }
        std::map<Key, ClippedPolygon> got;
        Key last{0, 0, 0};
        bool first = true, ordered = true;
        forEachCellPart(tri, depth, *range, [&](const CellCoord& cell, const ClippedPolygon& part) {
            EXPECT_EQ(cell.depth, depth);
            const Key key{cell.i, cell.j, cell.k};
            ordered = ordered && (first || last < key);
            first = false;
            last = key;
            got[key] = part;
        });
        EXPECT_TRUE(ordered) << "trial " << trial << ": not in (i, j, k) order";
        ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
        for (const auto& [key, part] : expected) {
            const auto it = got.find(key);
            ASSERT_NE(it, got.end()) << "trial " << trial;
            EXPECT_TRUE(samePart(it->second, part)) << "trial " << trial;
        }
        cells += expected.size();
    }
    EXPECT_GT(triangles, 3000u);
    EXPECT_GT(cells, 10000u);
}

}  // namespace
}  // namespace octex
