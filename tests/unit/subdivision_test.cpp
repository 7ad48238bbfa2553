// refineCage (subdivision.h): the hull points stay on the cage at every
// level, the surface is the scheme's, creases and the limit do what they say,
// and bad cages are refused in one line.
#include "octex/subdivision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace octex {
namespace {

// A cube of side 2 about the origin, six quads counter-clockwise from outside,
// each face its own UV square (every edge a UV seam).
PolygonCage cube() {
    PolygonCage c;
    for (int i = 0; i < 8; ++i) c.positions.push_back({i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0});
    const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    PolygonCage::UvSet uv;
    for (const auto& f : faces) {
        c.faceSizes.push_back(4);
        for (int k = 0; k < 4; ++k) {
            c.faceVertices.push_back(f[k]);
            uv.corners.push_back(uint32_t(uv.values.size()));
            uv.values.push_back({k == 1 || k == 2 ? 1.0f : 0.0f, k >= 2 ? 1.0f : 0.0f});
        }
    }
    c.uvSets.push_back(uv);
    return c;
}

PolygonCage octahedron() {
    PolygonCage c;
    c.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                  {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : faces) {
        c.faceSizes.push_back(3);
        c.faceVertices.insert(c.faceVertices.end(), f, f + 3);
    }
    return c;
}

double maxAbs(const std::array<float, 3>& p) { return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}); }

RefinedSurface refined(const PolygonCage& cage, SubdivisionScheme scheme, int level, bool limit = false) {
    SubdivisionOptions o;
    o.scheme = scheme;
    o.level = level;
    o.limit = limit;
    Result<RefinedSurface> r = refineCage(cage, o);
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return r.isOk() ? *r : RefinedSurface{};
}

using Key = std::array<long, 3>;
Key keyOf(const std::array<float, 3>& p) {
    return {std::lround(p[0] * 1e5), std::lround(p[1] * 1e5), std::lround(p[2] * 1e5)};
}

TEST(Subdivision, CatmullClarkHullStaysOnTheCageAtEveryLevel) {
    std::map<Key, std::array<float, 3>> previous;
    for (int level : {1, 2, 4}) {
        const RefinedSurface s = refined(cube(), SubdivisionScheme::CatmullClark, level);
        EXPECT_EQ(s.triangles.size(), size_t(6) * (size_t(1) << (2 * level)) * 2) << level;
        ASSERT_EQ(s.hullPositions.size(), s.surfacePositions.size());
        std::map<Key, std::array<float, 3>> hull;
        for (size_t v = 0; v < s.hullPositions.size(); ++v) {
            EXPECT_NEAR(maxAbs(s.hullPositions[v]), 1.0, 1e-6);  // on a face of the cube
            EXPECT_LE(maxAbs(s.surfacePositions[v]), 1.0 + 1e-6);
            hull[keyOf(s.hullPositions[v])] = s.surfacePositions[v];
        }
        // Every hull point of the coarser level is a hull point here: one point, one texture coordinate.
        for (const auto& [key, surface] : previous) EXPECT_TRUE(hull.count(key)) << level;
        previous = hull;
    }
}

TEST(Subdivision, CatmullClarkSurfaceShrinksAndCreasesKeepTheCube) {
    const RefinedSurface smooth = refined(cube(), SubdivisionScheme::CatmullClark, 2);
    double largest = 0.0;
    for (const auto& p : smooth.surfacePositions) largest = std::max(largest, double(maxAbs(p)));
    EXPECT_LT(largest, 0.9);  // a rounded cube: every point moved in from the cage

    PolygonCage sharp = cube();
    for (size_t f = 0; f < 6; ++f)
        for (size_t k = 0; k < 4; ++k) {
            const uint32_t a = sharp.faceVertices[f * 4 + k], b = sharp.faceVertices[f * 4 + (k + 1) % 4];
            if (a < b) sharp.creases.push_back({a, b, 10.0f});
        }
    for (const auto& p : refined(sharp, SubdivisionScheme::CatmullClark, 2).surfacePositions)
        EXPECT_NEAR(maxAbs(p), 1.0, 1e-6);  // every edge infinitely sharp: the cube itself

    PolygonCage corner = cube();
    corner.corners.push_back({7, 10.0f});
    const RefinedSurface cornered = refined(corner, SubdivisionScheme::CatmullClark, 2);
    bool kept = false;
    for (const auto& p : cornered.surfacePositions)
        kept =
            kept || (std::abs(p[0] - 1.0f) < 1e-6f && std::abs(p[1] - 1.0f) < 1e-6f && std::abs(p[2] - 1.0f) < 1e-6f);
    EXPECT_TRUE(kept) << "a sharp corner stays where the cage has it";
}

TEST(Subdivision, LimitPointsDoNotDependOnTheLevel) {
    // A refined vertex's limit point is that of the surface point it stands
    // for: the level-1 vertices, found again at level 2 by their hull points,
    // have the same limit positions.
    const RefinedSurface one = refined(cube(), SubdivisionScheme::CatmullClark, 1, true);
    const RefinedSurface two = refined(cube(), SubdivisionScheme::CatmullClark, 2, true);
    const RefinedSurface twoLevel = refined(cube(), SubdivisionScheme::CatmullClark, 2, false);
    std::map<Key, std::array<float, 3>> limitAtTwo;
    for (size_t v = 0; v < two.hullPositions.size(); ++v)
        limitAtTwo[keyOf(two.hullPositions[v])] = two.surfacePositions[v];
    for (size_t v = 0; v < one.hullPositions.size(); ++v) {
        const auto it = limitAtTwo.find(keyOf(one.hullPositions[v]));
        ASSERT_NE(it, limitAtTwo.end());
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(it->second[a], one.surfacePositions[v][a], 1e-5);
    }
    double moved = 0.0;
    for (size_t v = 0; v < two.surfacePositions.size(); ++v)
        for (int a = 0; a < 3; ++a)
            moved = std::max(moved, double(std::abs(two.surfacePositions[v][a] - twoLevel.surfacePositions[v][a])));
    EXPECT_GT(moved, 1e-3) << "--limit moves the refined vertices";
}

TEST(Subdivision, UvSeamsSplitVerticesAndUvsStayInTheirSquares) {
    const RefinedSurface s = refined(cube(), SubdivisionScheme::CatmullClark, 2);
    ASSERT_EQ(s.uvSets.size(), 1u);
    ASSERT_EQ(s.uvSets[0].size(), s.surfacePositions.size());
    for (const auto& uv : s.uvSets[0]) {
        EXPECT_GE(uv[0], -1e-6f);
        EXPECT_LE(uv[0], 1.0f + 1e-6f);
        EXPECT_GE(uv[1], -1e-6f);
        EXPECT_LE(uv[1], 1.0f + 1e-6f);
    }
    // Each face is its own UV island: 6 × 5 × 5 vertices at level 2.
    EXPECT_EQ(s.surfacePositions.size(), 6u * 25u);
}

TEST(Subdivision, LoopHullStaysOnTheOctahedron) {
    for (int level : {1, 3}) {
        const RefinedSurface s = refined(octahedron(), SubdivisionScheme::Loop, level);
        EXPECT_EQ(s.triangles.size(), size_t(8) << (2 * level));
        for (size_t v = 0; v < s.hullPositions.size(); ++v) {
            const auto& h = s.hullPositions[v];
            EXPECT_NEAR(std::abs(h[0]) + std::abs(h[1]) + std::abs(h[2]), 1.0, 1e-6);
            const auto& p = s.surfacePositions[v];
            EXPECT_LT(std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]), 1.0 + 1e-6);
        }
    }
}

std::string refusal(const PolygonCage& cage, SubdivisionOptions options = {}) {
    Result<RefinedSurface> r = refineCage(cage, options);
    EXPECT_FALSE(r.isOk());
    if (r.isOk()) return "";
    const std::string m = r.status().message();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
}

TEST(Subdivision, BadCagesAreRefusedInOneLine) {
    PolygonCage wide;
    for (int i = 0; i < 300; ++i) wide.positions.push_back({std::cos(i * 0.021), std::sin(i * 0.021), 0.0});
    wide.faceSizes.push_back(300);
    for (uint32_t i = 0; i < 300; ++i) wide.faceVertices.push_back(i);
    EXPECT_NE(refusal(wide).find("face 0 has 300 corners"), std::string::npos);

    PolygonCage fin = cube();  // a third face on edge 0-2
    fin.positions.push_back({-2.0, 0.0, 0.0});
    fin.faceSizes.push_back(3);
    fin.faceVertices.insert(fin.faceVertices.end(), {0, 2, 8});
    fin.uvSets.clear();
    EXPECT_NE(refusal(fin).find("non-manifold"), std::string::npos);

    PolygonCage crease = cube();
    crease.creases.push_back({0, 7, 2.0f});  // a diagonal of the cube: no face has it
    EXPECT_NE(refusal(crease).find("crease on edge 0-7"), std::string::npos);

    PolygonCage past = cube();
    past.faceVertices[5] = 8;
    EXPECT_NE(refusal(past).find("past the 8 vertices"), std::string::npos);

    PolygonCage uvs = cube();
    uvs.uvSets[0].corners.pop_back();
    EXPECT_NE(refusal(uvs).find("UV set 0 has 23 corner indices for 24 corners"), std::string::npos);

    PolygonCage nan = cube();
    nan.positions[3][1] = std::nan("");
    EXPECT_NE(refusal(nan).find("vertex 3 is not finite"), std::string::npos);

    SubdivisionOptions loop;
    loop.scheme = SubdivisionScheme::Loop;
    EXPECT_NE(refusal(cube(), loop).find("Loop subdivision takes triangles only"), std::string::npos);

    SubdivisionOptions deep;
    deep.level = kMaxSubdivisionLevel + 1;
    EXPECT_NE(refusal(cube(), deep).find("subdivision level 9"), std::string::npos);
    deep.level = kMaxSubdivisionLevel;
    PolygonCage big;
    for (int i = 0; i < 4 * 400; ++i) big.positions.push_back({double(i), double(i % 4 == 1 || i % 4 == 2), 0.0});
    for (uint32_t q = 0; q < 400; ++q) {
        big.faceSizes.push_back(4);
        for (uint32_t k = 0; k < 4; ++k) big.faceVertices.push_back(4 * q + k);
    }
    EXPECT_NE(refusal(big, deep).find("over the limit"), std::string::npos);
}

TEST(Subdivision, SchemeNames) {
    EXPECT_EQ(parseSubdivisionScheme("catmull-clark"), SubdivisionScheme::CatmullClark);
    EXPECT_EQ(parseSubdivisionScheme("loop"), SubdivisionScheme::Loop);
    EXPECT_FALSE(parseSubdivisionScheme("bilinear"));
    EXPECT_EQ(toString(SubdivisionScheme::Loop), "loop");
}

}  // namespace
}  // namespace octex
