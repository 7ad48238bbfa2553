// Several textures from one rasterization (bakeUvMapSet, uv_bake.h) and
// normal maps baked into texture-space normals (BakeInput::normals).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "octex/lookup.h"
#include "octex/normal_map.h"
#include "octex/uv_bake.h"

namespace {

using namespace octex;
using V3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;

// A unit square in z = 0, u along +x and v along +y, facing +z.
struct Quad {
    TriangleMesh mesh;
    std::vector<std::array<float, 2>> uvs;
    std::vector<std::array<float, 4>> tangents;
    Quad() {
        mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
        mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
        mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
        uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        // Image-up (the map's +Y) is −v = −y: bitangent w · (z × x) = w · (+y) = −y.
        tangents.assign(4, {1, 0, 0, -1});
    }
};

// A map of `size`² texels whose every texel is f(u, v) at its centre.
template <typename F>
TextureMap mapOf(int size, F f) {
    TextureMap m;
    m.width = m.height = size;
    m.texels.resize(size_t(size) * size_t(size) * 4);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const std::array<float, 4> c = f((x + 0.5) / size, (y + 0.5) / size);
            for (int k = 0; k < 4; ++k) m.texels[(size_t(y) * size_t(size) + size_t(x)) * 4 + size_t(k)] = c[size_t(k)];
        }
    return m;
}

BakeInput inputOf(const Quad& q, const TextureMap& map, ChannelLayout layout, int depth, int limit = 0) {
    BakeInput in;
    BakeMaterial m;
    m.map = &map;
    in.materials.push_back(m);
    BakePrimitive p;
    p.mesh = &q.mesh;
    p.uvs = &q.uvs;
    p.tangents = &q.tangents;
    in.primitives.push_back(p);
    in.layout = layout;
    in.depth = depth;
    in.localDepthLimit = limit;
    in.root = RootCube::around({0, 0, 0}, {1, 1, 0}, depth);
    return in;
}

const ChannelLayout kRgb{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};
const ChannelLayout kGrey{1, SampleType::U16, ColorSpace::Data, Role::Occlusion, false};

TEST(UvBakeSet, EachTextureGetsTheBytesItsOwnBakeMakes) {
    const Quad q;
    const TextureMap colour = mapOf(64, [](double u, double v) {
        return std::array<float, 4>{float(u), float(0.5 + 0.5 * std::sin(9 * v)), float(u * v), 1};
    });
    const TextureMap grey = mapOf(64, [](double u, double v) {
        return std::array<float, 4>{float(0.5 + 0.4 * std::cos(7 * u + 3 * v)), 0, 0, 1};
    });
    const BakeInput a = inputOf(q, colour, kRgb, 6), b = inputOf(q, grey, kGrey, 6);
    const Result<std::vector<Octree>> set = bakeUvMapSet({a, b});
    ASSERT_TRUE(set) << set.status().message();
    ASSERT_EQ(set->size(), 2u);
    const Result<Octree> aloneA = bakeUvMaps(a), aloneB = bakeUvMaps(b);
    ASSERT_TRUE(aloneA && aloneB);
    EXPECT_TRUE((*set)[0] == *aloneA);
    EXPECT_TRUE((*set)[1] == *aloneB);
    EXPECT_NE((*set)[0].layout(), (*set)[1].layout());
}

TEST(UvBakeSet, TrianglesTakeTheFinestDepthOfAnyTexture) {
    const Quad q;
    const auto pattern = [](double u, double v) { return std::array<float, 4>{float(u), float(v), 0.5f, 1}; };
    const TextureMap coarse = mapOf(32, pattern), fine = mapOf(512, pattern);
    const BakeInput a = inputOf(q, coarse, kRgb, 5, 10), b = inputOf(q, fine, kGrey, 5, 10);
    ASSERT_LT(deepestDepth(a), deepestDepth(b));
    EXPECT_EQ(deepestDepth(std::vector<BakeInput>{a, b}), deepestDepth(b));
    EXPECT_EQ(medianTexelSize(std::vector<BakeInput>{a, b}), medianTexelSize(b));
    const Result<std::vector<Octree>> set = bakeUvMapSet({a, b});
    ASSERT_TRUE(set) << set.status().message();
    const OctreeStats sa = (*set)[0].stats(), sb = (*set)[1].stats();
    EXPECT_EQ(sa.leaves, sb.leaves);
    EXPECT_EQ(sa.nodes, sb.nodes);
    EXPECT_EQ(sa.deepestLeaf, deepestDepth(b));
    EXPECT_EQ(sa.leavesPerDepth, sb.leavesPerDepth);
}

TEST(UvBakeSet, TexturesOfDifferentSurfacesOrDepthsAreRefused) {
    const Quad q, other;
    const TextureMap map = mapOf(16, [](double, double) { return std::array<float, 4>{0.5f, 0.5f, 0.5f, 1}; });
    const BakeInput a = inputOf(q, map, kRgb, 5);
    BakeInput deeper = inputOf(q, map, kRgb, 6);
    EXPECT_EQ(bakeUvMapSet({a, deeper}).status().code(), Errc::InvalidArgument);
    BakeInput elsewhere = inputOf(other, map, kRgb, 5);
    EXPECT_EQ(bakeUvMapSet({a, elsewhere}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(bakeUvMapSet({}).status().code(), Errc::InvalidArgument);
}

// The tangent-space normal of the map at (u, v): tilted by a smooth pattern.
V3 tangentNormal(double u, double v) {
    const V3 n{0.45 * std::sin(2 * kPi * u), 0.35 * std::cos(2 * kPi * v), 1.0};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    return {n[0] / l, n[1] / l, n[2] / l};
}

TEST(UvBakeNormals, APlaneGivesBackTheAnalyticRestNormalsWithinOneDegree) {
    const Quad q;
    const TextureMap map = mapOf(256, [](double u, double v) {
        const V3 n = tangentNormal(u, v);
        return std::array<float, 4>{float(0.5 * (n[0] + 1)), float(0.5 * (n[1] + 1)), float(0.5 * (n[2] + 1)), 1};
    });
    BakeInput in = inputOf(q, map, {3, SampleType::U16, ColorSpace::Data, Role::Other, false}, 7);
    in.normals = true;
    const Result<Octree> tree = bakeUvMaps(in);
    ASSERT_TRUE(tree) << tree.status().message();
    const OctreeAccess access(*tree);
    Sampler sampler(access);
    double worst = 0.0;
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) {
            const double x = 0.1 + 0.8 * i / 40.0, y = 0.1 + 0.8 * j / 40.0;
            float stored[3];
            ASSERT_TRUE(sampler.sample({x, y, 0.0}, Filter::Smooth, stored).ok());
            const std::array<float, 3> n = unbiasNormal(stored);
            // Texture space: the map's X along the tangent (+x), its Y along the bitangent (−y).
            const V3 t = tangentNormal(x, y);
            const V3 want{t[0], -t[1], t[2]};
            const double c = n[0] * want[0] + n[1] * want[1] + n[2] * want[2];
            worst = std::max(worst, std::acos(std::min(1.0, c)) * 180.0 / kPi);
        }
    EXPECT_LT(worst, 1.0);
}

TEST(UvBakeNormals, NormalScaleTiltsAndMaterialsWithoutAMapGiveTheSurfaceNormal) {
    const Quad q;
    const TextureMap map = mapOf(16, [](double, double) {
        return std::array<float, 4>{float(0.5 * (0.6 + 1)), 0.5f, float(0.5 * (0.8 + 1)), 1};
    });
    BakeInput in = inputOf(q, map, {3, SampleType::U16, ColorSpace::Data, Role::Other, false}, 4);
    in.normals = true;
    in.materials[0].normalScale = 0.5f;
    const auto normalAt = [](const BakeInput& input) {
        const Result<Octree> tree = bakeUvMaps(input);
        EXPECT_TRUE(tree);
        const OctreeAccess access(*tree);
        Sampler sampler(access);
        float stored[3] = {0, 0, 0};
        EXPECT_TRUE(sampler.sample({0.5, 0.5, 0.0}, Filter::Smooth, stored).ok());
        return unbiasNormal(stored);
    };
    const std::array<float, 3> scaled = normalAt(in);
    const double l = std::hypot(0.3, 0.8);
    EXPECT_NEAR(scaled[0], 0.3 / l, 2e-3);
    EXPECT_NEAR(scaled[1], 0.0, 2e-3);
    EXPECT_NEAR(scaled[2], 0.8 / l, 2e-3);

    in.materials[0] = BakeMaterial{};
    in.materials[0].scale = {0, 0, 0, 0};
    in.materials[0].offset = {0.5f, 0.5f, 1.0f, 1.0f};
    const std::array<float, 3> flat = normalAt(in);
    EXPECT_NEAR(flat[2], 1.0, 1e-4);
}

// The depth rule for normal maps (BakeInput::texelDepthOffset, kNormalExtraDepth,
// DESIGN.md §7.2): their triangles are matched kNormalExtraDepth levels deeper
// than their texels, and so the Smooth look-up keeps texel-scale detail that
// it blurs away at the depth the texels match.
TEST(UvBakeNormals, NormalMapsAreBakedDeeperThanTheirTexelsMatch) {
    ASSERT_GE(kNormalExtraDepth, 1);
    const Quad q;
    // Bumps of 4 and 6 texels' period on a 64² map: detail near the texels' scale.
    constexpr int kSize = 64;
    const TextureMap map = mapOf(kSize, [](double u, double v) {
        const V3 n{0.5 * std::sin(2 * kPi * kSize / 4 * u), 0.5 * std::cos(2 * kPi * kSize / 6 * v), 1.0};
        const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        return std::array<float, 4>{float(0.5 * (n[0] / l + 1)), float(0.5 * (n[1] / l + 1)),
                                    float(0.5 * (n[2] / l + 1)), 1};
    });
    const ChannelLayout layout{3, SampleType::U16, ColorSpace::Data, Role::Other, false};
    // The depth each rule picks for the quad (extent 1), with local depths up to kMaxDepth.
    const auto bakeAtRule = [&](int offset) {
        BakeInput in = inputOf(q, map, layout, 1);
        in.normals = true;
        in.texelDepthOffset = offset;
        const int depth = depthMatchingTexels(medianTexelSize(in), 1.0);
        BakeInput at = inputOf(q, map, layout, depth, kMaxDepth);
        at.normals = true;
        at.texelDepthOffset = offset;
        return at;
    };
    const BakeInput texels = bakeAtRule(0), normal = bakeAtRule(kNormalExtraDepth);
    EXPECT_NEAR(medianTexelSize(normal), std::ldexp(medianTexelSize(texels), -kNormalExtraDepth), 1e-12);
    EXPECT_EQ(deepestDepth(normal), deepestDepth(texels) + kNormalExtraDepth);
    for (uint8_t d : triangleDepths(normal)) EXPECT_EQ(int(d), normal.depth);

    // The mean angle between the Smooth look-up and the map read bilinearly, as a --uv render reads it.
    const auto meanError = [&](const BakeInput& in) {
        const Result<Octree> tree = bakeUvMaps(in);
        EXPECT_TRUE(tree) << tree.status().message();
        const OctreeAccess access(*tree);
        Sampler sampler(access);
        double sum = 0.0;
        int count = 0;
        for (int i = 0; i < 97; ++i)
            for (int j = 0; j < 97; ++j) {
                const double x = 0.1 + 0.8 * i / 96.0, y = 0.1 + 0.8 * j / 96.0;
                float stored[3], texel[4];
                EXPECT_TRUE(sampler.sample({x, y, 0.0}, Filter::Smooth, stored).ok());
                const std::array<float, 3> n = unbiasNormal(stored);
                map.sampleBilinear(x, y, WrapMode::Repeat, WrapMode::Repeat, texel);
                const V3 want = tangentToTextureNormal(texel, 1.0, {0, 0, 1}, {1, 0, 0, -1});
                const double c = n[0] * want[0] + n[1] * want[1] + n[2] * want[2];
                sum += std::acos(std::min(1.0, c)) * 180.0 / kPi;
                ++count;
            }
        return sum / count;
    };
    const double atTexels = meanError(texels), atRule = meanError(normal);
    EXPECT_GT(atTexels, 5.0);  // the old rule: cells of the texels' size blur the bumps
    EXPECT_LT(atRule, 3.0) << "at the texels' depth " << atTexels;
}

}  // namespace
