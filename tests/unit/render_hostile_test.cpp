// Hostile geometry and cameras for the renderer (issue 9, item 2): what Embree's
// float rays cannot trace is refused with a one-line error before it reaches
// Embree (whose ray.valid() assertion aborted the process), and every camera
// and scene that is accepted renders.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "octex/render.h"
#include "render_fixtures.h"

namespace octex {
namespace {

// Two triangles: the square of side `side` centred on (cx, 0, 0) in the plane z = 0.
RenderMesh square(double side, double cx) {
    RenderMesh m;
    const float h = float(side / 2), x = float(cx);
    m.posed = {{x - h, -h, 0}, {x + h, -h, 0}, {x + h, h, 0}, {x - h, h, 0}};
    m.rest = m.posed;
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

Camera lookingAtOrigin(std::array<double, 3> position) {
    Camera c;
    c.position = position;
    c.target = {0, 0, 0};
    c.up = {0, 1, 0};
    c.width = c.height = 8;
    return c;
}

void expectOneLineNaming(const Status& s, const std::string& field) {
    EXPECT_NE(s.message().find(field), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
}

TEST(RenderHostile, VerticesFloatRaysCannotTraceAreRefusedNamingTheVertex) {
    for (const float far : {1e20f, -1.1e12f, 3e38f, FLT_MAX}) {
        RenderMesh mesh = square(1.0, 0.0);
        mesh.posed[2][0] = far;
        const Result<RenderScene> scene = RenderScene::build({mesh});
        ASSERT_FALSE(scene) << far;
        EXPECT_EQ(scene.status().code(), Errc::InvalidData);
        expectOneLineNaming(scene.status(), "mesh 0: vertex 2");
    }
    // A model whose bounds are finite floats but whose extent overflows float arithmetic.
    RenderMesh wide = square(1.0, 0.0);
    wide.posed[0][1] = -3e38f;
    wide.posed[2][1] = 3e38f;
    EXPECT_EQ(RenderScene::build({wide}).status().code(), Errc::InvalidData);
    // The range's end is accepted, and renders.
    RenderMesh edge = square(1.0, 0.0);
    edge.posed[2] = {float(kMaxRenderCoordinate), float(kMaxRenderCoordinate), float(-kMaxRenderCoordinate)};
    const Result<RenderScene> scene = RenderScene::build({edge});
    ASSERT_TRUE(scene) << scene.status().message();
    const Camera c = frameView(scene->bounds(), View::Front, 8, 8);
    if (c.validate()) {
        EXPECT_TRUE(scene->render(c, test_support::ConstantShader(0.5f), {}).isOk());
    }
}

TEST(RenderHostile, CamerasWhoseRaysStartBeyondTheRangeAreRefused) {
    // The camera files: position 1e20 and 1e300, ortho_height 1e300.
    for (const double far : {1e20, 1e300, -1.0000001e12}) {
        const Status s = lookingAtOrigin({0, far, 5}).validate();
        ASSERT_FALSE(s) << far;
        EXPECT_EQ(s.code(), Errc::InvalidArgument);
        expectOneLineNaming(s, "position");
    }
    for (const double height : {1e300, 1.7976931348623157e308, 2.1e12}) {
        Camera c = lookingAtOrigin({0, 0, 5});
        c.orthoHeight = height;
        const Status s = c.validate();
        ASSERT_FALSE(s) << height;
        expectOneLineNaming(s, "ortho_height");
    }
    // A wide orthographic image reaches further than its height says.
    Camera wide = lookingAtOrigin({0, 0, 5});
    wide.orthoHeight = 1e9;
    wide.width = kMaxCameraPixels;
    EXPECT_FALSE(wide.validate());
    EXPECT_GT(rayOriginExtent(wide), kMaxRenderCoordinate);
    wide.width = 8;
    EXPECT_TRUE(wide.validate());
    EXPECT_NEAR(rayOriginExtent(wide), 5e8, 1.0);
    // Tiny fields of view and image heights whose half-extents would underflow.
    Camera tiny = lookingAtOrigin({0, 0, 5});
    tiny.yfovDeg = 1e-310;
    expectOneLineNaming(tiny.validate(), "yfov_deg");
    tiny.yfovDeg = 30;
    tiny.orthoHeight = 5e-324;
    expectOneLineNaming(tiny.validate(), "ortho_height");
    // The ends of the ranges are accepted.
    EXPECT_TRUE(lookingAtOrigin({kMaxRenderCoordinate, -kMaxRenderCoordinate, 5}).validate());
    tiny.orthoHeight = kMinCameraExtent;
    EXPECT_TRUE(tiny.validate());
    tiny.orthoHeight.reset();
    tiny.yfovDeg = kMinCameraExtent;
    EXPECT_TRUE(tiny.validate());
    tiny.yfovDeg = std::nextafter(180.0, 0.0);
    EXPECT_TRUE(tiny.validate());
}

TEST(RenderHostile, ACameraTooFarForFloatRaysToResolveTheModelIsRefused) {
    const Result<RenderScene> unit = RenderScene::build({square(1.0, 0.0)});
    ASSERT_TRUE(unit);
    // 1e11 from a unit model: floats there are 8192 apart.
    const Status far = unit->checkCamera(lookingAtOrigin({0, 0, 1e11}));
    ASSERT_FALSE(far);
    EXPECT_EQ(far.code(), Errc::InvalidArgument);
    expectOneLineNaming(far, "model's size");
    EXPECT_EQ(unit->render(lookingAtOrigin({0, 0, 1e11}), test_support::ConstantShader(0.5f), {}).status().code(),
              Errc::InvalidArgument);
    // 1e5 away (floats 0.0078 apart) is fine, and so is the same distance from a larger model.
    EXPECT_TRUE(unit->checkCamera(lookingAtOrigin({0, 0, 1e5})));
    const Result<RenderScene> large = RenderScene::build({square(1e5, 0.0)});
    ASSERT_TRUE(large);
    EXPECT_TRUE(large->checkCamera(lookingAtOrigin({0, 0, 1e11})));
    // A camera that Camera::validate() refuses is refused here too.
    EXPECT_FALSE(unit->checkCamera(lookingAtOrigin({0, 0, 1e20})));
}

// A double of random magnitude 2^-60 .. 2^60, either sign.
double wild(std::mt19937_64& rng) {
    const int exponent = int(rng() % 121) - 60;
    return (rng() & 1 ? -1 : 1) * std::ldexp(1 + double(rng() >> 12) * 0x1p-52, exponent);
}

TEST(RenderHostile, EveryCameraTheChecksAcceptRendersAndNoneAborts) {
    std::mt19937_64 rng(91);
    std::vector<Result<RenderScene>> scenes;
    scenes.push_back(RenderScene::build({square(1.0, 0.0)}));
    scenes.push_back(RenderScene::build({square(1.0, 1e6)}));  // far from the origin
    scenes.push_back(RenderScene::build({square(1e11, 0.0)}));
    for (const auto& s : scenes) ASSERT_TRUE(s) << s.status().message();
    int rendered = 0;
    for (int n = 0; n < 600; ++n) {
        Camera c;
        c.position = {wild(rng), wild(rng), wild(rng)};
        c.target = {wild(rng), wild(rng), wild(rng)};
        c.up = {wild(rng), wild(rng), wild(rng)};
        if (n % 5 == 0)  // up (nearly) parallel to the view
            for (int a = 0; a < 3; ++a)
                c.up[size_t(a)] = (c.target[size_t(a)] - c.position[size_t(a)]) * (1 + 1e-6 * a);
        c.yfovDeg = n % 7 == 0 ? std::ldexp(1.0, -int(rng() % 1000)) : 180.0 * double(rng() >> 11) * 0x1p-53;
        c.width = 1 + int(rng() % 6);
        c.height = 1 + int(rng() % 6);
        if (n % 2) c.orthoHeight = wild(rng) * wild(rng) * (rng() & 1 ? 1 : 1e-250);
        if (c.orthoHeight) c.orthoHeight = std::abs(*c.orthoHeight);
        const RenderScene& scene = *scenes[size_t(n) % scenes.size()];
        const Status accepted = scene.checkCamera(c);
        const Result<std::vector<float>> image =
            scene.render(c, test_support::ConstantShader(0.5f), {1, Shading::Lambert});
        EXPECT_EQ(image.isOk(), accepted.isOk()) << image.status().message();
        if (!accepted) {
            EXPECT_EQ(accepted.code(), Errc::InvalidArgument);
            EXPECT_EQ(accepted.message().find('\n'), std::string::npos);
        }
        rendered += image.isOk();
    }
    EXPECT_GT(rendered, 100);
}

}  // namespace
}  // namespace octex
