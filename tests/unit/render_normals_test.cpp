// Shading normals in the renderer (issue 13 item 3): posedShadingNormal's
// rest-to-posed transform, Lambert with an octree normal texture against the
// analytic max(0, n · (−d)), a posed (rotated) mesh lit with its rotated
// normals, and no normal source giving the geometric Lambert bit for bit.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include "octex/normal_map.h"
#include "octex/octree.h"
#include "octex/rasterize.h"
#include "octex/render.h"
#include "render_fixtures.h"

namespace octex {
namespace {

using test_support::orthoFront;
using Triangle = std::array<std::array<double, 3>, 3>;

double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
std::array<double, 3> edge(const Triangle& t, int k) {
    return {t[size_t(k)][0] - t[0][0], t[size_t(k)][1] - t[0][1], t[size_t(k)][2] - t[0][2]};
}
std::array<double, 3> unitNormalOf(const Triangle& t) {
    const auto a = edge(t, 1), b = edge(t, 2);
    std::array<double, 3> c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double l = std::sqrt(dot3(c, c));
    return {c[0] / l, c[1] / l, c[2] / l};
}

TEST(PosedShadingNormal, TheIdentityWhereRestAndPosedAgree) {
    const Triangle t{{{0.1, 0.2, 0.3}, {1.3, -0.2, 0.5}, {0.4, 0.9, -0.7}}};
    const std::array<double, 3> n{0.48, -0.6, 0.64};  // unit, not the triangle's normal
    const std::optional<std::array<double, 3>> p = posedShadingNormal(t, t, n);
    ASSERT_TRUE(p);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR((*p)[size_t(a)], n[size_t(a)], 1e-12);
}

TEST(PosedShadingNormal, IsTheInverseTransposeOfTheDeformation) {
    // A sheared, stretched and moved triangle: A⁻ᵀ n keeps n's products with
    // the rest edges and normal, carried (A e, A n_rest), up to one scale.
    const Triangle rest{{{0.0, 0.0, 0.0}, {1.0, 0.2, 0.1}, {0.3, 1.0, -0.2}}};
    const Triangle posed{{{2.0, 1.0, 0.0}, {2.5, 1.9, 0.4}, {1.1, 1.6, 1.3}}};
    const std::array<double, 3> n{0.6, 0.0, 0.8};
    const std::optional<std::array<double, 3>> p = posedShadingNormal(rest, posed, n);
    ASSERT_TRUE(p);
    EXPECT_NEAR(dot3(*p, *p), 1.0, 1e-12);
    const double k = dot3(*p, unitNormalOf(posed)) / dot3(n, unitNormalOf(rest));
    EXPECT_NEAR(dot3(*p, edge(posed, 1)), k * dot3(n, edge(rest, 1)), 1e-12);
    EXPECT_NEAR(dot3(*p, edge(posed, 2)), k * dot3(n, edge(rest, 2)), 1e-12);
    EXPECT_GT(k, 0.0);
    // The rest triangle's own normal goes to the posed one's.
    const std::optional<std::array<double, 3>> own = posedShadingNormal(rest, posed, unitNormalOf(rest));
    ASSERT_TRUE(own);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR((*own)[size_t(a)], unitNormalOf(posed)[size_t(a)], 1e-12);
}

TEST(PosedShadingNormal, NothingWhereATriangleHasNoArea) {
    const Triangle good{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
    const Triangle line{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}};
    const std::array<double, 3> n{0, 0, 1};
    EXPECT_FALSE(posedShadingNormal(good, line, n));
    EXPECT_FALSE(posedShadingNormal(line, good, n));
    EXPECT_FALSE(posedShadingNormal(good, good, {0, 0, 0}));
}

// ---------------------------------------------------------------------------
// Renders.

constexpr double kSlope = 0.6;  // the normal field's tilt per unit of x, radians

// The analytic normal field of the plane z = 0: tilted by kSlope·x about +y.
std::array<double, 3> fieldNormal(double x) { return {std::sin(kSlope * x), 0.0, std::cos(kSlope * x)}; }

// The square [-1, 1]² of the plane z = 0, posed as rest rotated by `angle` about +y.
RenderMesh plane(double angle) {
    RenderMesh m;
    m.rest = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const double c = std::cos(angle), s = std::sin(angle);
    for (const auto& p : m.rest) m.posed.push_back({float(c * p[0] + s * p[2]), p[1], float(-s * p[0] + c * p[2])});
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

// A normal texture of the field: the plane rasterized at depth 7, biased, 16-bit.
Octree normalTexture() {
    const FunctionColorSource field([](const SurfaceSample& s, float* rgba) {
        const std::array<float, 3> b = biasNormal(fieldNormal(s.position[0]));
        for (int c = 0; c < 3; ++c) rgba[c] = b[size_t(c)];
        rgba[3] = 1.0f;
    });
    RasterInput in;
    in.triangles = {{{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}}}, {{{-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}}};
    in.layout = ChannelLayout{3, SampleType::U16, ColorSpace::Data, Role::Other, false};
    in.depth = 7;
    in.root = RootCube::around({-1, -1, 0}, {1, 1, 0}, in.depth);
    in.color = &field;
    return rasterizeSurface(in, {}).value();
}

// Gives `normal` (or nothing) everywhere, counting the contexts made.
class ConstantNormals final : public NormalShader {
    struct Context final : NormalContext {
        explicit Context(const ConstantNormals& s) : shader(s) {}
        Result<bool> normal(const SurfaceHit&, std::array<double, 3>& n) override {
            if (!shader.normal) return false;
            n = *shader.normal;
            return true;
        }
        const ConstantNormals& shader;
    };

public:
    explicit ConstantNormals(std::optional<std::array<double, 3>> n) : normal(n) {}
    std::unique_ptr<NormalContext> newContext() const override {
        ++contexts;
        return std::make_unique<Context>(*this);
    }
    std::optional<std::array<double, 3>> normal;
    mutable std::atomic<int> contexts{0};
};

std::vector<float> render(const RenderMesh& mesh, Shading shading, const NormalShader* normals, int size,
                          RenderStats* stats = nullptr) {
    const RenderScene scene = RenderScene::build({mesh}).value();
    RenderOptions options;
    options.samplesPerPixel = 16;  // the jitter of a pixel's samples about its centre: below 1e-3 here
    options.shading = shading;
    options.normals = normals;
    const test_support::ConstantShader white(1.0f);
    return scene.render(orthoFront(size), white, options, stats).value();
}

// The world x at the centre of pixel column `x` of orthoFront(size).
double worldX(int x, int size) { return -1.0 + (x + 0.5) * 2.0 / size; }

TEST(RenderNormals, LambertWithANormalTextureIsTheAnalyticCosine) {
    const Octree tree = normalTexture();
    const OctreeAccess access(tree);
    Result<std::unique_ptr<NormalShader>> normals = makeOctreeNormalShader(access);
    ASSERT_TRUE(normals) << normals.status().message();
    const int size = 64;
    RenderStats stats;
    const std::vector<float> image = render(plane(0.0), Shading::Lambert, normals->get(), size, &stats);
    EXPECT_EQ(stats.shadingNormals, stats.hits);
    double worst = 0.0;
    for (int y = 4; y < size - 4; ++y)
        for (int x = 4; x < size - 4; ++x) {
            const float* px = &image[(size_t(y) * size + size_t(x)) * 4];
            ASSERT_FLOAT_EQ(px[3], 1.0f);
            const double expected = std::max(0.0, fieldNormal(worldX(x, size))[2]);  // n · (−d), d = −z
            worst = std::max(worst, std::abs(px[0] - expected));
        }
    EXPECT_LT(worst, 2e-3);
    // The geometric normal would light every pixel fully: the field tilts by up to 0.6 rad.
    EXPECT_LT(image[(size_t(size / 2) * size + 2) * 4], 0.9f);
}

TEST(RenderNormals, APosedMeshIsLitWithItsNormalsRotated) {
    const Octree tree = normalTexture();
    const OctreeAccess access(tree);
    const std::unique_ptr<NormalShader> normals = makeOctreeNormalShader(access).value();
    const double angle = 0.4;  // posed = rest rotated about +y: normals turn by it too
    const int size = 64;
    const std::vector<float> image = render(plane(angle), Shading::Lambert, normals.get(), size);
    const std::vector<float> geometric = render(plane(angle), Shading::Lambert, nullptr, size);
    double worst = 0.0;
    int compared = 0;
    for (int y = 4; y < size - 4; ++y)
        for (int x = 0; x < size; ++x) {
            const double restX = worldX(x, size) / std::cos(angle);  // the posed plane's x = cos(angle) · rest x
            if (std::abs(restX) > 0.85) continue;
            const float* px = &image[(size_t(y) * size + size_t(x)) * 4];
            ASSERT_FLOAT_EQ(px[3], 1.0f);
            // The rotated field normal (sin(θ + angle), 0, cos(θ + angle)) against d = −z.
            const double expected = std::max(0.0, std::cos(kSlope * restX + angle));
            worst = std::max(worst, std::abs(px[0] - expected));
            ++compared;
        }
    EXPECT_GT(compared, 1000);
    EXPECT_LT(worst, 3e-3);
    // Without the rotation the left of the plane (θ ≈ −angle) would be lit fully.
    const size_t left = (size_t(size / 2) * size + 12) * 4;
    EXPECT_NEAR(geometric[left], std::cos(angle), 1e-6);
    EXPECT_GT(std::abs(image[left] - geometric[left]), 0.05);
}

TEST(RenderNormals, NoNormalSourceIsTheGeometricLambertBitForBit) {
    const RenderMesh tilted = plane(0.5);
    RenderStats stats;
    const std::vector<float> plain = render(tilted, Shading::Lambert, nullptr, 32, &stats);
    EXPECT_EQ(stats.shadingNormals, 0u);
    int full = 0;
    for (size_t i = 0; i < plain.size(); i += 4) {
        if (plain[i + 3] != 1.0f) continue;
        EXPECT_NEAR(plain[i], std::cos(0.5), 1e-6);
        ++full;
    }
    EXPECT_GT(full, 100);
    // A source that has no normal anywhere: the same bits, and no hit counted.
    const ConstantNormals none(std::nullopt);
    const std::vector<float> withNone = render(tilted, Shading::Lambert, &none, 32, &stats);
    EXPECT_EQ(stats.shadingNormals, 0u);
    EXPECT_GT(none.contexts.load(), 0);
    ASSERT_EQ(withNone.size(), plain.size());
    EXPECT_EQ(std::memcmp(withNone.data(), plain.data(), plain.size() * sizeof(float)), 0);
    // Unlit ignores a source and makes no context of it.
    const ConstantNormals up(std::array<double, 3>{0.0, 0.0, 1.0});
    const std::vector<float> unlit = render(tilted, Shading::Unlit, nullptr, 32);
    const std::vector<float> unlitUp = render(tilted, Shading::Unlit, &up, 32);
    EXPECT_EQ(up.contexts.load(), 0);
    EXPECT_EQ(std::memcmp(unlit.data(), unlitUp.data(), unlit.size() * sizeof(float)), 0);
}

TEST(RenderNormals, ANormalIsFacedLikeTheGeometricNormal) {
    // The rest normal (0, 0, ±1), carried onto the plane tilted by 0.5: lit as
    // the geometric normal, whichever side the source's normal points to.
    const RenderMesh tilted = plane(0.5);
    const std::vector<float> plain = render(tilted, Shading::Lambert, nullptr, 32);
    for (const double side : {1.0, -1.0}) {
        const ConstantNormals n(std::array<double, 3>{0.0, 0.0, side});
        RenderStats stats;
        const std::vector<float> lit = render(tilted, Shading::Lambert, &n, 32, &stats);
        EXPECT_EQ(stats.shadingNormals, stats.hits);
        for (size_t i = 0; i < plain.size(); ++i) EXPECT_NEAR(lit[i], plain[i], 1e-6) << side;
    }
}

TEST(RenderNormals, AnOctreeNormalShaderNeedsThreeChannels) {
    const Octree grey(ChannelLayout{1, SampleType::U8, ColorSpace::Data, Role::Other, false}, RootCube{}, 4);
    const OctreeAccess access(grey);
    EXPECT_EQ(makeOctreeNormalShader(access).status().code(), Errc::InvalidArgument);
}

}  // namespace
}  // namespace octex
