// Minification in the renderer (issue 11 item 4): the footprint every hit
// carries (render.h), and the thin-sheet acceptance of paper §3.5.2 (Fig. 5):
// two sheets a quarter of a finest cell apart, red facing +Z above, blue
// facing -Z below, rendered from far above. Mip look-ups must show red alone;
// with validity switched off the same render turns purple (so the test can
// see bleeding), and the point look-up (the Smooth B-spline's 3x3x3 stencil
// reaches the blue cells under the red ones) bleeds too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "octex/camera.h"
#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/octree.h"
#include "octex/render.h"
#include "octex/uv_bake.h"

namespace octex {
namespace {

// ---------------------------------------------------------------------------
// The footprint.

TEST(Footprint, Formula) {
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 1, 1.0, 1.0, 1.0), 0.1);
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 2, 1.0, 1.0, 1.0), 0.05);   // half a pixel per sample
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 1, -0.5, 1.0, 1.0), 0.2);   // stretched at 60 degrees
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 1, 0.01, 1.0, 1.0), 0.4);   // the floor: at most 4x
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 1, 1.0, 4.0, 1.0), 0.2);    // rest twice the posed size
    EXPECT_DOUBLE_EQ(footprintWidth(0.1, 1, 1.0, 4.0, 0.0), 0.1);    // no posed area: no scale
    EXPECT_EQ(footprintWidth(std::nan(""), 1, 1.0, 1.0, 1.0), 0.0);  // NaN: a point look-up
    EXPECT_EQ(footprintWidth(0.1, 1, 1.0, std::nan(""), 1.0), 0.0);
}

/// Records the footprint of the hit nearest the image's centre.
class FootprintProbe final : public SurfaceShader {
public:
    struct Context final : ShadingContext {
        explicit Context(const FootprintProbe& p) : probe(p) {}
        Result<bool> shade(const SurfaceHit& hit, float* rgb) override {
            const double d = std::hypot(hit.direction[0], hit.direction[1]);  // off the view axis
            if (d < probe.bestOffset) {
                probe.bestOffset = d;
                probe.footprint = hit.footprint;
            }
            rgb[0] = rgb[1] = rgb[2] = 1.0f;
            return true;
        }
        const FootprintProbe& probe;
    };
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<Context>(*this); }
    mutable double bestOffset = std::numeric_limits<double>::infinity(), footprint = -1.0;
};

/// A square in the plane z = 0, [-1, 1]², rest positions `restScale` times the posed ones.
RenderMesh square(double restScale) {
    RenderMesh m;
    m.posed = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    for (const auto& p : m.posed)
        m.rest.push_back({float(p[0] * restScale), float(p[1] * restScale), float(p[2] * restScale)});
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

TEST(Footprint, FromTheCamera) {
    Result<RenderScene> scene = RenderScene::build({square(2.0)});
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    RenderOptions options;
    options.samplesPerPixel = 4;  // 2x2 strata
    {
        Camera camera;  // orthographic, 0.5 world units over 32 pixels, looking straight down
        camera.position = {0, 0, 5};
        camera.width = camera.height = 32;
        camera.orthoHeight = 0.5;
        FootprintProbe probe;
        ASSERT_TRUE(scene.value().render(camera, probe, options).isOk());
        EXPECT_NEAR(probe.footprint, 0.5 / 32 / 2 * 2.0, 1e-12);
    }
    {
        Camera camera;  // perspective at distance 5 along the axis
        camera.position = {0, 0, 5};
        camera.width = camera.height = 33;
        camera.yfovDeg = 20.0;
        FootprintProbe probe;
        ASSERT_TRUE(scene.value().render(camera, probe, options).isOk());
        const double pixel = 5.0 * 2.0 * std::tan(10.0 * M_PI / 180.0) / 33;
        EXPECT_NEAR(probe.footprint, pixel / 2 * 2.0, pixel * 1e-3);  // the centre ray: t within 0.1% of 5
    }
}

// ---------------------------------------------------------------------------
// Thin sheets.

constexpr int kDepth = 8;          // the finest depth D
constexpr uint32_t kRedZ = 129;    // k: odd, so k and k - 1 share every ancestor
constexpr uint32_t kSheetLo = 64;  // the sheets cover cells [64, 192) in x and y: [0.25, 0.75)
constexpr uint32_t kSheetHi = 192;

/// The texture: red leaves (flag +Z) in z-cell k, blue ones (flag -Z) in z-cell k - 1, mip values computed.
Octree thinSheetTexture() {
    ChannelLayout layout;  // RGB u8 sRGB
    std::vector<LeafSample> leaves;
    for (uint32_t i = kSheetLo; i < kSheetHi; ++i)
        for (uint32_t j = kSheetLo; j < kSheetHi; ++j) {
            LeafSample red, blue;
            red.cell = {kDepth, i, j, kRedZ};
            red.value[0] = 255;
            red.normalFlags = kNormalPosZ;
            blue.cell = {kDepth, i, j, kRedZ - 1};
            blue.value[2] = 255;
            blue.normalFlags = kNormalNegZ;
            leaves.push_back(red);
            leaves.push_back(blue);
        }
    Result<Octree> tree = buildOctree(layout, RootCube{}, kDepth, std::move(leaves));
    EXPECT_TRUE(tree.isOk()) << tree.status().message();
    Octree t = std::move(tree).value();
    computeMipValues(t);
    return t;
}

/// The two sheets at z = k·c ± c/8 in texture space (posed = rest).
RenderScene thinSheetScene() {
    const double c = 1.0 / double(1 << kDepth);
    const float lo = float(kSheetLo * c), hi = float(kSheetHi * c);
    std::vector<RenderMesh> meshes;
    for (const double z : {kRedZ * c + c / 8, kRedZ * c - c / 8}) {
        RenderMesh m;
        const float fz = float(z);
        m.posed = {{lo, lo, fz}, {hi, lo, fz}, {hi, hi, fz}, {lo, hi, fz}};
        m.rest = m.posed;
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        meshes.push_back(std::move(m));
    }
    Result<RenderScene> scene = RenderScene::build(std::move(meshes));
    EXPECT_TRUE(scene.isOk()) << scene.status().message();
    return std::move(scene).value();
}

/// 8-bit sRGB code of a linear value.
double code(double linear) { return 255.0 * double(linearToSrgb(float(std::clamp(linear, 0.0, 1.0)))); }

struct ImageColours {
    int covered = 0;
    double maxRedError = 0.0;  ///< over covered pixels, the largest distance from (255, 0, 0), in codes
    double maxBlue = 0.0;      ///< the largest blue code
    double meanBlue = 0.0;
    std::string describe() const {
        return std::to_string(covered) + " covered pixels, at most " + std::to_string(maxRedError) +
               " codes from red, blue up to " + std::to_string(maxBlue) + " (mean " + std::to_string(meanBlue) + ")";
    }
};

/// The covered pixels' un-premultiplied colours, in 8-bit sRGB codes.
ImageColours colours(const std::vector<float>& image) {
    ImageColours c;
    for (size_t p = 0; p + 3 < image.size(); p += 4) {
        const double a = image[p + 3];
        if (a <= 0.0) continue;
        const double r = code(image[p] / a), g = code(image[p + 1] / a), b = code(image[p + 2] / a);
        ++c.covered;
        c.maxRedError = std::max({c.maxRedError, 255.0 - r, g, b});
        c.maxBlue = std::max(c.maxBlue, b);
        c.meanBlue += b;
    }
    if (c.covered) c.meanBlue /= c.covered;
    return c;
}

ImageColours renderSheets(const RenderScene& scene, const TextureAccess& access, OctreeShaderFilter filter, int spp) {
    Camera camera;  // straight down from +Z: a finest cell (1/256) is under 1/8 of a pixel
    camera.position = {0.5, 0.5, 5.0};
    camera.target = {0.5, 0.5, 0.0};
    camera.width = camera.height = 64;
    camera.yfovDeg = 30.0;
    const double pixel = (5.0 - 0.51) * 2.0 * std::tan(15.0 * M_PI / 180.0) / 64;
    EXPECT_GT(pixel, 8.0 / 256.0);
    RenderOptions options;
    options.samplesPerPixel = spp;
    const std::unique_ptr<SurfaceShader> shader = makeOctreeShader(access, filter);
    Result<std::vector<float>> image = scene.render(camera, *shader, options);
    EXPECT_TRUE(image.isOk()) << image.status().message();
    return image.isOk() ? colours(image.value()) : ImageColours{};
}

TEST(MinificationRender, ThinSheetsStayRed) {
    const Octree tree = thinSheetTexture();
    const RenderScene scene = thinSheetScene();
    const OctreeAccess valid(tree);  // kDefaultBleedTolerance
    const OctreeAccess noValidity(tree, std::numeric_limits<double>::infinity());
    for (const int spp : {1, 4}) {
        const ImageColours point = renderSheets(scene, valid, OctreeShaderFilter::Point, spp);
        const ImageColours mip = renderSheets(scene, valid, OctreeShaderFilter::Mip, spp);
        const ImageColours bleeding = renderSheets(scene, noValidity, OctreeShaderFilter::Mip, spp);
        const std::string what = "spp " + std::to_string(spp) + ": mip: " + mip.describe() +
                                 "; point: " + point.describe() + "; mip without validity: " + bleeding.describe();
        ASSERT_GT(mip.covered, 100) << what;
        EXPECT_LE(mip.maxRedError, 3.0) << what;
        EXPECT_GT(bleeding.meanBlue, 30.0) << what;  // visibly purple: the test sees bleeding
        EXPECT_EQ(bleeding.covered, mip.covered) << what;
        std::printf("[thin sheets] %s\n", what.c_str());
    }
}

// ---------------------------------------------------------------------------
// The real two-sided sheet, TwoSidedPlane (when ../shared/assets has it).
//
// It is one double-sided quad in the plane y = 0 (normal +Y) with one
// baseColor map (256², browns: mean sRGB about 149 76 39), so its front is
// seen from the top and its back from the bottom. Both sides look the same
// texture up, at the same rest positions, with one normal flag (its face's),
// so there is no second layer to bleed from. What minification must do there
// is average the map: the far render's mean colour (over covered pixels, in
// linear light) must be within 4 8-bit codes of a near render's, from the
// front (top) and from the back (bottom).

std::string assetPath(const std::string& name) {
    return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name + "/" + name + ".gltf";
}

std::array<double, 3> meanColour(const std::vector<float>& image, double* coverage) {
    std::array<double, 3> sum{};
    double weight = 0.0;
    for (size_t p = 0; p + 3 < image.size(); p += 4) {
        for (int c = 0; c < 3; ++c) sum[size_t(c)] += image[p + size_t(c)];  // premultiplied
        weight += image[p + 3];
    }
    if (coverage) *coverage = weight;
    for (double& s : sum) s = weight > 0 ? s / weight : 0.0;
    return sum;
}

TEST(MinificationRender, TwoSidedPlane) {
    const std::string path = assetPath("TwoSidedPlane");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    Result<std::unique_ptr<UvBakeJob>> job = prepareUvBake(scene.value(), GltfMapRole::BaseColor, 0);
    ASSERT_TRUE(job.isOk()) << job.status().message();
    Result<Octree> baked = bakeUvMaps(job.value()->input());
    ASSERT_TRUE(baked.isOk()) << baked.status().message();
    Octree tree = std::move(baked).value();
    orNormalFlagsUp(tree);
    computeMipValues(tree);
    const OctreeAccess access(tree);

    std::vector<RenderMesh> meshes;
    for (const GltfPrimitive& p : scene.value().primitives)
        meshes.push_back({p.mesh.positions, p.mesh.positions, p.mesh.triangles});
    Result<RenderScene> rs = RenderScene::build(std::move(meshes));
    ASSERT_TRUE(rs.isOk()) << rs.status().message();
    const std::unique_ptr<SurfaceShader> mip = makeOctreeShader(access, OctreeShaderFilter::Mip);
    RenderOptions options;
    options.samplesPerPixel = 4;
    for (const View view : {View::Top, View::Bottom}) {
        const Camera nearCamera = frameView(rs.value().bounds(), view, 256, 256);
        Camera farCamera = frameView(rs.value().bounds(), view, 256, 256);
        for (int a = 0; a < 3; ++a) {  // 32 times as far: the plane is about 8 pixels across
            const size_t i = size_t(a);
            farCamera.position[i] = farCamera.target[i] + 32.0 * (farCamera.position[i] - farCamera.target[i]);
        }
        Result<std::vector<float>> nearImage = rs.value().render(nearCamera, *mip, options);
        Result<std::vector<float>> farImage = rs.value().render(farCamera, *mip, options);
        ASSERT_TRUE(nearImage.isOk() && farImage.isOk());
        double nearCoverage = 0, farCoverage = 0;
        const auto nearMean = meanColour(nearImage.value(), &nearCoverage);
        const auto farMean = meanColour(farImage.value(), &farCoverage);
        ASSERT_GT(farCoverage, 4.0) << toString(view);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(code(farMean[size_t(c)]), code(nearMean[size_t(c)]), 4.0) << toString(view) << " channel " << c;
        std::printf("[TwoSidedPlane] %s: near mean (%.1f %.1f %.1f), far mean (%.1f %.1f %.1f) in sRGB codes\n",
                    toString(view), code(nearMean[0]), code(nearMean[1]), code(nearMean[2]), code(farMean[0]),
                    code(farMean[1]), code(farMean[2]));
    }
}

}  // namespace
}  // namespace octex
