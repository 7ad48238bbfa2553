// RenderScene: coverage, rest-pose look-ups on a posed mesh, determinism, bad scenes.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "octex/render.h"
#include "render_fixtures.h"

namespace octex {
namespace {

using test_support::orthoFront;

// A square of side `side` in the plane z = z0, centred on (cx, cy).
RenderMesh square(double side, double cx, double cy, double z0) {
    RenderMesh m;
    const float h = float(side / 2);
    m.posed = {{float(cx) - h, float(cy) - h, float(z0)},
               {float(cx) + h, float(cy) - h, float(z0)},
               {float(cx) + h, float(cy) + h, float(z0)},
               {float(cx) - h, float(cy) + h, float(z0)}};
    m.rest = m.posed;
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

// Colours a hit with its rest position mapped to [0, 1] (x, y) and 0.5.
class RestShader final : public SurfaceShader {
    struct Context final : ShadingContext {
        Result<bool> shade(const SurfaceHit& hit, float* rgb) override {
            rgb[0] = float(hit.rest[0] * 0.5 + 0.5);
            rgb[1] = float(hit.rest[1] * 0.5 + 0.5);
            rgb[2] = 0.5f;
            return true;
        }
    };

public:
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<Context>(); }
};

double alphaSum(const std::vector<float>& image) {
    double sum = 0.0;
    for (size_t i = 3; i < image.size(); i += 4) sum += image[i];
    return sum;
}

TEST(Render, CoverageIsTheShareOfTheImageTheModelCovers) {
    std::vector<RenderMesh> meshes;
    meshes.push_back(square(1.0, 0.0, 0.0, 0.0));  // a quarter of the 2×2 view
    Result<RenderScene> scene = RenderScene::build(std::move(meshes));
    ASSERT_TRUE(scene) << scene.status().message();
    RestShader shader;
    RenderStats stats;
    RenderOptions options;
    options.samplesPerPixel = 16;
    Result<std::vector<float>> image = scene->render(orthoFront(64), shader, options, &stats);
    ASSERT_TRUE(image) << image.status().message();
    EXPECT_NEAR(alphaSum(*image) / (64.0 * 64.0), 0.25, 1e-9);  // edges fall on pixel edges
    EXPECT_EQ(stats.samples, 64u * 64u * 16u);
    EXPECT_EQ(stats.hits, 64u * 64u * 16u / 4u);
    // Inside, colour = rest position; outside, nothing.
    const float* centre = &(*image)[(32u * 64u + 32u) * 4u];
    EXPECT_NEAR(centre[0], 0.5, 0.02);
    EXPECT_NEAR(centre[1], 0.5, 0.02);
    EXPECT_FLOAT_EQ(centre[3], 1.0f);
    EXPECT_FLOAT_EQ((*image)[3], 0.0f);  // the top-left corner
}

TEST(Render, HitsAreLookedUpAtTheirRestPosition) {
    RenderMesh m = square(1.0, 0.0, 0.0, 0.0);
    for (auto& p : m.posed) p[0] += 0.5f;  // posed moved right; rest stays
    std::vector<RenderMesh> meshes{m};
    Result<RenderScene> scene = RenderScene::build(std::move(meshes));
    ASSERT_TRUE(scene);
    RestShader shader;
    Result<std::vector<float>> image = scene->render(orthoFront(64), shader, {});
    ASSERT_TRUE(image);
    // Pixel column 48 sees world x = -1 + 48.5 / 32 on the posed square, whose
    // rest position is 0.5 to the left of that.
    const float* px = &(*image)[(32u * 64u + 48u) * 4u];
    EXPECT_FLOAT_EQ(px[3], 1.0f);
    const double restX = -1.0 + 48.5 / 32.0 - 0.5;
    EXPECT_NEAR(px[0], restX * 0.5 + 0.5, 0.01);
}

TEST(Render, TheSameImageForAnyNumberOfThreads) {
    std::vector<RenderMesh> meshes{square(1.3, 0.1, -0.2, 0.0), square(0.7, -0.3, 0.4, 0.5)};
    Result<RenderScene> scene = RenderScene::build(std::move(meshes));
    ASSERT_TRUE(scene);
    RestShader shader;
    Camera camera = orthoFront(97);
    camera.orthoHeight.reset();  // perspective
    camera.yfovDeg = 35.0;
    RenderOptions options;
    options.samplesPerPixel = 5;
    options.shading = Shading::Lambert;
    std::vector<float> one, two;
    tbb::task_arena(1).execute([&] { one = scene->render(camera, shader, options).value(); });
    tbb::task_arena(2).execute([&] { two = scene->render(camera, shader, options).value(); });
    ASSERT_EQ(one.size(), two.size());
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
    EXPECT_GT(alphaSum(one), 0.0);
}

TEST(Render, ACameraLookingAwaySeesNothing) {
    std::vector<RenderMesh> meshes{square(1.0, 0.0, 0.0, 0.0)};
    Result<RenderScene> scene = RenderScene::build(std::move(meshes));
    ASSERT_TRUE(scene);
    Camera away = orthoFront(16);
    away.orthoHeight.reset();
    away.target = {0, 0, 10};  // from z = 5 looking +z
    RestShader shader;
    RenderStats stats;
    Result<std::vector<float>> image = scene->render(away, shader, {}, &stats);
    ASSERT_TRUE(image);
    EXPECT_EQ(stats.hits, 0u);
    EXPECT_EQ(alphaSum(*image), 0.0);
}

TEST(Render, BadScenesAndOptionsAreRefused) {
    EXPECT_EQ(RenderScene::build({}).status().code(), Errc::InvalidArgument);
    RenderMesh bad = square(1.0, 0.0, 0.0, 0.0);
    bad.rest.pop_back();
    EXPECT_EQ(RenderScene::build({bad}).status().code(), Errc::InvalidArgument);
    RenderMesh nan = square(1.0, 0.0, 0.0, 0.0);
    nan.posed[1][2] = std::nanf("");
    EXPECT_EQ(RenderScene::build({nan}).status().code(), Errc::InvalidData);
    RenderMesh index = square(1.0, 0.0, 0.0, 0.0);
    index.triangles[1][2] = 9;
    EXPECT_EQ(RenderScene::build({index}).status().code(), Errc::InvalidArgument);

    Result<RenderScene> scene = RenderScene::build({square(1.0, 0.0, 0.0, 0.0)});
    ASSERT_TRUE(scene);
    RestShader shader;
    RenderOptions options;
    options.samplesPerPixel = 0;
    EXPECT_EQ(scene->render(orthoFront(8), shader, options).status().code(), Errc::InvalidArgument);
    Camera camera = orthoFront(8);
    camera.target = camera.position;
    EXPECT_EQ(scene->render(camera, shader, {}).status().code(), Errc::InvalidArgument);
}

}  // namespace
}  // namespace octex
