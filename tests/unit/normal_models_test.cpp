// The generated normal-map models (tests/cli/normal_models.py): every KIND
// loads with loadGltfScene, its tangent frames are the ones the script laid
// out, and its map, tangents and normals together give the sidecar's analytic
// texture-space normals. Skipped when python3 is not installed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/normal_map.h"
#include "scratch_dir.h"

namespace {

using namespace octex;
using octex::test_support::ScratchDir;
using Json = nlohmann::json;
using V3 = std::array<double, 3>;

const char* const kKinds[] = {"plane", "mirrored", "negative-scale", "skinned"};

bool havePython() { return std::system("python3 -c '' >/dev/null 2>&1") == 0; }

/// Runs the script for `kind` into `dir`; the model's path, empty on failure.
std::string generate(const ScratchDir& dir, const std::string& kind) {
    const std::string out = dir.file(kind + ".gltf");
    const std::string cmd =
        "python3 '" + std::string(OCTEX_SOURCE_DIR) + "/tests/cli/normal_models.py' " + kind + " '" + out + "'";
    return std::system(cmd.c_str()) == 0 ? out : std::string();
}

// The model of `kind`, generated and loaded at its rest pose; a failure names the kind.
Result<GltfScene> generateAndLoad(const ScratchDir& dir, const std::string& kind) {
    const std::string path = generate(dir, kind);
    if (path.empty()) return invalidData(kind + ": normal_models.py failed");
    Result<GltfScene> scene = loadGltfScene(path);
    if (!scene) return invalidData(kind + ": " + scene.status().message());
    return scene;
}

Json sidecar(const ScratchDir& dir, const std::string& kind) {
    std::ifstream in(dir.file(kind + ".json"));
    return Json::parse(in);
}

#define SKIP_WITHOUT_PYTHON() \
    if (!havePython()) GTEST_SKIP() << "no python3"

V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

TEST(NormalModels, EveryKindLoadsWithItsTangentFrames) {
    SKIP_WITHOUT_PYTHON();
    ScratchDir dir;
    for (const std::string kind : kKinds) {
        Result<GltfScene> r = generateAndLoad(dir, kind);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        ASSERT_EQ(r->primitives.size(), 1u) << kind;
        const GltfPrimitive& p = r->primitives[0];
        const GltfMaterial& mat = r->materials.at(0);
        ASSERT_NE(mat.map(GltfMapRole::Normal), nullptr) << kind;
        ASSERT_NE(mat.map(GltfMapRole::BaseColor), nullptr) << kind;
        ASSERT_EQ(p.tangents.size(), p.mesh.positions.size()) << kind;
        EXPECT_EQ(sidecar(dir, kind)["tangents"], kind == "mirrored" ? "generated" : "file") << kind;
        for (const auto& tri : p.mesh.triangles) {
            // The mirrored island (x > 0 of "mirrored") and the mirroring node
            // run u along -x; everything else along +x. Image-up is +y throughout.
            double cx = 0;
            for (uint32_t v : tri) cx += p.mesh.positions[v][0] / 3.0;
            const bool uAlongMinusX = kind == "negative-scale" || (kind == "mirrored" && cx > 0);
            for (uint32_t v : tri) {
                const auto& t = p.tangents[v];
                EXPECT_NEAR(t[0], uAlongMinusX ? -1.0 : 1.0, 1e-6) << kind << " vertex " << v;
                EXPECT_NEAR(t[1], 0.0, 1e-6) << kind << " vertex " << v;
                EXPECT_NEAR(t[2], 0.0, 1e-6) << kind << " vertex " << v;
                EXPECT_EQ(t[3], uAlongMinusX ? -1.0f : 1.0f) << kind << " vertex " << v;
                const V3 n{p.mesh.normals[v][0], p.mesh.normals[v][1], p.mesh.normals[v][2]};
                const V3 b = cross(n, {t[0], t[1], t[2]});
                EXPECT_NEAR(t[3] * b[1], 1.0, 1e-6) << kind << " vertex " << v << ": the bitangent is +y";
            }
        }
    }
}

TEST(NormalModels, SkinnedStripBendsAtOneSecond) {
    SKIP_WITHOUT_PYTHON();
    ScratchDir dir;
    const std::string path = generate(dir, "skinned");
    ASSERT_FALSE(path.empty());
    GltfLoadOptions options;
    options.poseSeconds = 1.0;
    Result<GltfScene> r = loadGltfScene(path, options);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    EXPECT_DOUBLE_EQ(r->animationSeconds, 1.0);
    const GltfPrimitive& p = r->primitives.at(0);
    ASSERT_EQ(p.posedPositions.size(), p.mesh.positions.size());
    const double c = std::cos(3.14159265358979323846 / 4), s = std::sin(3.14159265358979323846 / 4);
    int far = 0;
    for (size_t v = 0; v < p.mesh.positions.size(); ++v) {
        const auto& rest = p.mesh.positions[v];
        const auto& posed = p.posedPositions[v];
        const double dx = rest[0] - 1.0;
        const bool turned = rest[0] >= 1.0f;  // joint 1's vertices turn 45° about +y through (1, 0, 0)
        EXPECT_NEAR(posed[0], turned ? 1.0 + c * dx : rest[0], 1e-5) << v;
        EXPECT_NEAR(posed[1], rest[1], 1e-5) << v;
        EXPECT_NEAR(posed[2], turned ? -s * dx : 0.0, 1e-5) << v;
        EXPECT_NEAR(p.posedNormals[v][0], turned ? s : 0.0, 1e-5) << v;
        EXPECT_NEAR(p.posedNormals[v][2], turned ? c : 1.0, 1e-5) << v;
        far += rest[0] == 2.0f;
    }
    EXPECT_EQ(far, 5);
}

/// The sidecar's analytic texture-space normal at (x, y); `nearRim` says the
/// point lies within `margin` of a cap's rim, where the map's texels straddle it.
V3 expectedNormal(const Json& side, double x, double y, double margin, bool& nearRim) {
    const double cap = side["cap_radius_xy"], sphere = side["sphere_radius_xy"];
    nearRim = false;
    for (const Json& c : side["bumps_xy"]) {
        const double dx = x - c[0].get<double>(), dy = y - c[1].get<double>();
        const double d = std::sqrt(dx * dx + dy * dy);
        nearRim = nearRim || std::abs(d - cap) < margin;
        if (d < cap) return {dx / sphere, dy / sphere, std::sqrt(sphere * sphere - d * d) / sphere};
    }
    return {0, 0, 1};
}

TEST(NormalModels, MapTangentsAndNormalsGiveTheAnalyticNormals) {
    SKIP_WITHOUT_PYTHON();
    ScratchDir dir;
    for (const std::string kind : kKinds) {
        Result<GltfScene> r = generateAndLoad(dir, kind);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        const Json side = sidecar(dir, kind);
        const GltfPrimitive& p = r->primitives.at(0);
        const GltfMaterial& mat = r->materials.at(0);
        Result<Image> map = readImage(dir.file(side["normal_map"].get<std::string>()));
        ASSERT_TRUE(map.isOk()) << map.status().message();
        ASSERT_EQ(map->width, side["map_size"].get<int>());
        const auto& uvs = p.uvSets.at(static_cast<size_t>(mat.normal->uvSet()));
        const double x0 = side["extent_xy"][0][0], y0 = side["extent_xy"][0][1];
        const double x1 = side["extent_xy"][1][0], y1 = side["extent_xy"][1][1];
        const double margin = 3.0 / map->width * 2.0;  // three texels, in model units
        int inBumps = 0, compared = 0;
        for (int j = 0; j < 60; ++j)
            for (int i = 0; i < 60; ++i) {
                const double x = x0 + (x1 - x0) * (i + 0.5) / 60, y = y0 + (y1 - y0) * (j + 0.5) / 60;
                bool nearRim = false;
                const V3 want = expectedNormal(side, x, y, margin, nearRim);
                if (nearRim) continue;
                // The triangle holding (x, y) in texture space (z = 0), by barycentrics.
                for (const auto& t : p.mesh.triangles) {
                    const auto &a = p.mesh.positions[t[0]], &b = p.mesh.positions[t[1]], &c = p.mesh.positions[t[2]];
                    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                    const double l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
                    const double l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
                    const double l0 = 1 - l1 - l2;
                    if (l0 < 0 || l1 < 0 || l2 < 0) continue;
                    const double l[3] = {l0, l1, l2};
                    double u = 0, v = 0;
                    V3 n{0, 0, 0};
                    std::array<double, 4> tan{0, 0, 0, p.tangents[t[0]][3]};
                    for (int k = 0; k < 3; ++k) {
                        u += l[k] * uvs[t[k]][0];
                        v += l[k] * uvs[t[k]][1];
                        for (int e = 0; e < 3; ++e) {
                            n[e] += l[k] * p.mesh.normals[t[k]][e];
                            tan[e] += l[k] * p.tangents[t[k]][e];
                        }
                    }
                    const int ti = std::min(map->width - 1, static_cast<int>(u * map->width));
                    const int tj = std::min(map->height - 1, static_cast<int>(v * map->height));
                    const uint8_t* px = &map->pixels[static_cast<size_t>((tj * map->width + ti) * map->channels)];
                    const float rgb[3] = {px[0] / 255.0f, px[1] / 255.0f, px[2] / 255.0f};
                    const V3 got = tangentToTextureNormal(rgb, mat.normalScale, n, tan);
                    for (int e = 0; e < 3; ++e)
                        EXPECT_NEAR(got[e], want[e], 0.03) << kind << " at (" << x << ", " << y << ") component " << e;
                    ++compared;
                    inBumps += want[2] < 0.999;
                    break;
                }
            }
        EXPECT_GT(compared, 2500) << kind;
        EXPECT_GT(inBumps, 200) << kind;
    }
}

// The depth rule for normal maps through prepareUvBake (UvBakePlan::normalExtraDepth,
// DESIGN.md §7.2): kNormalExtraDepth levels deeper than the texel rule without a
// budget; a budget that only the texel rule fits takes the extra levels back.
TEST(NormalModels, NormalMapsAreBakedDeeperWithinTheBudget) {
    SKIP_WITHOUT_PYTHON();
    ScratchDir dir;
    const auto budgetOf = [&](int extra, double ratio) {
        Result<GltfScene> scene = generateAndLoad(dir, "plane");
        EXPECT_TRUE(scene.isOk()) << scene.status().message();
        UvBakePlan plan;
        plan.normalExtraDepth = extra;
        plan.maxRatio2d = ratio;
        Result<std::unique_ptr<UvBakeJob>> job = prepareUvBake(scene.value(), GltfMapRole::Normal, 0, plan);
        EXPECT_TRUE(job.isOk()) << job.status().message();
        EXPECT_EQ(deepestDepth((*job)->inputs), (*job)->budget.chosenDepth);
        return (*job)->budget;
    };
    const DepthBudget texels = budgetOf(0, 0.0), normal = budgetOf(kNormalExtraDepth, 0.0);
    EXPECT_FALSE(normal.capped());
    EXPECT_EQ(normal.extraDepth, kNormalExtraDepth);
    EXPECT_EQ(normal.baseDepth, texels.baseDepth + kNormalExtraDepth);
    EXPECT_EQ(normal.chosenDepth, texels.chosenDepth + kNormalExtraDepth);
    // A budget just above the texel rule's estimate: its depths, not shallower.
    const DepthBudget fitted = budgetOf(kNormalExtraDepth, 1.01 * texels.estimatedBytes / texels.mapBytes);
    EXPECT_TRUE(fitted.capped());
    EXPECT_EQ(fitted.baseDepth, texels.baseDepth);
    EXPECT_EQ(fitted.chosenDepth, texels.chosenDepth);
    EXPECT_LE(fitted.estimatedBytes, 1.01 * texels.estimatedBytes);
}

}  // namespace
