// Posing glTF models at a time (node animation, skins) and glTF cameras
// (formats/gltf/gltf_pose.cpp, loadGltfScene with GltfLoadOptions).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;
using octex::test_support::ScratchDir;
using Json = nlohmann::json;
using V3 = std::array<double, 3>;

std::string assetPath(const std::string& name) {
    return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name + "/" + name + ".gltf";
}

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

const double kS45 = std::sqrt(0.5);

/// The animated test model. Node 1 (translation (0, 0, 5), static) is the
/// root; its child node 0 carries the triangle (1,0,0) (0,1,0) (0,0,0) and
/// three channels over keys at 0, 1, 2 s: translation LINEAR (0,0,0) (2,0,0)
/// (2,4,0); rotation (interpolation `rotInterp`) identity, 90° about z, 180°
/// about z; scale CUBICSPLINE values 1, 2, 2 with out-tangent (1,0,0) at key 0
/// and in-tangent (0,0,-1) at key 1 (others 0). Node 2, a child of node 0 at
/// (0,0,10) turned 90° about y, holds camera 0. The rest TRS of node 0 equal
/// the keys at 0 s.
struct AnimatedModel {
    std::string rotInterp = "STEP";
    std::vector<float> times{0, 1, 2};
    int translationSampler = 0;
    int translationOutputCount = 3;
    float translationX1 = 2;     // translation key 1's x
    float lastRotationSign = 1;  // -1: key 2 is the same rotation as the other quaternion sign

    Json json(const std::string& bin, size_t binBytes) const {
        Json j = Json::parse(R"({
          "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [1]}],
          "nodes": [
            {"mesh": 0, "children": [2]},
            {"translation": [0, 0, 5], "children": [0]},
            {"camera": 0, "translation": [0, 0, 10], "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476],
             "name": "camNode"}],
          "cameras": [{"type": "perspective", "name": "shot", "perspective": {"yfov": 0.8, "znear": 0.1}}],
          "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
          "animations": [{"name": "move", "samplers": [
              {"input": 1, "output": 2, "interpolation": "LINEAR"},
              {"input": 1, "output": 3, "interpolation": "STEP"},
              {"input": 1, "output": 4, "interpolation": "CUBICSPLINE"}],
            "channels": [
              {"sampler": 0, "target": {"node": 0, "path": "translation"}},
              {"sampler": 1, "target": {"node": 0, "path": "rotation"}},
              {"sampler": 2, "target": {"node": 0, "path": "scale"}}]}],
          "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5126, "count": 9, "type": "VEC3"}],
          "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 12},
            {"buffer": 0, "byteOffset": 48, "byteLength": 36},
            {"buffer": 0, "byteOffset": 84, "byteLength": 48},
            {"buffer": 0, "byteOffset": 132, "byteLength": 108}]
        })");
        j["buffers"] = Json::array({{{"uri", bin}, {"byteLength", binBytes}}});
        j["animations"][0]["samplers"][1]["interpolation"] = rotInterp;
        j["animations"][0]["channels"][0]["sampler"] = translationSampler;
        j["accessors"][2]["count"] = translationOutputCount;
        return j;
    }

    std::string bin() const {
        std::vector<float> f{1, 0, 0, 0, 1, 0, 0, 0, 0};  // positions
        f.insert(f.end(), times.begin(), times.end());
        f.insert(f.end(), {0, 0, 0, translationX1, 0, 0, 2, 4, 0});
        const float s = static_cast<float>(kS45);
        f.insert(f.end(), {0, 0, 0, 1, 0, 0, s, s, 0, 0, lastRotationSign, 0});
        // scale: (in, value, out) per key
        f.insert(f.end(), {0, 0, 0,  1, 1, 1, 1, 0, 0,  //
                           0, 0, -1, 2, 2, 2, 0, 0, 0,  //
                           0, 0, 0,  2, 2, 2, 0, 0, 0});
        std::string b(f.size() * 4, '\0');
        std::memcpy(b.data(), f.data(), b.size());
        return b;
    }

    std::string write(const ScratchDir& dir, const std::string& name) const {
        const std::string b = bin();
        writeFile(dir.file(name + ".bin"), b);
        const std::string path = dir.file(name + ".gltf");
        writeFile(path, json(name + ".bin", b.size()).dump());
        return path;
    }
};

Result<GltfScene> posed(const std::string& path, double t) {
    GltfLoadOptions o;
    o.poseSeconds = t;
    return loadGltfScene(path, o);
}

void expectNear(const std::array<float, 3>& p, const V3& want, double tol, const std::string& what) {
    for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(p[c], want[c], tol) << what << " axis " << c;
}

void expectNear(const std::array<double, 3>& p, const V3& want, double tol, const std::string& what) {
    for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(p[c], want[c], tol) << what << " axis " << c;
}

/// The posed vertices of the test model at t, by hand: world = T(0,0,5) * T(t) * R(t) * S(t).
std::vector<V3> handPosed(const V3& tr, double angleZ, const V3& sc) {
    const V3 rest[3] = {{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 0}}};
    std::vector<V3> out;
    for (const V3& v : rest) {
        const double x = v[0] * sc[0], y = v[1] * sc[1], z = v[2] * sc[2];
        const double c = std::cos(angleZ), s = std::sin(angleZ);
        out.push_back({{c * x - s * y + tr[0], s * x + c * y + tr[1], z + tr[2] + 5}});
    }
    return out;
}

void expectPose(const GltfScene& s, const std::vector<V3>& want, const std::string& what) {
    ASSERT_EQ(s.primitives.size(), 1u);
    const GltfPrimitive& p = s.primitives[0];
    ASSERT_EQ(p.posedPositions.size(), 3u);
    for (size_t i = 0; i < 3; ++i)
        expectNear(p.posedPositions[i], want[i], 1e-5, what + " vertex " + std::to_string(i));
}

TEST(GltfPose, LinearStepAndCubicSplineMatchHandComputedTransforms) {
    ScratchDir dir;
    const std::string path = AnimatedModel{}.write(dir, "anim");
    // t = 0.5: translation (1,0,0); STEP rotation holds identity; scale Hermite
    // at s = 0.5: 1.5 + 0.125 * out-tangent - 0.125 * in-tangent = (1.625, 1.5, 1.625).
    {
        auto r = posed(path, 0.5);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        expectPose(r.value(), handPosed({{1, 0, 0}}, 0, {{1.625, 1.5, 1.625}}), "t=0.5");
        EXPECT_FALSE(r.value().poseClamped);
        EXPECT_DOUBLE_EQ(r.value().animationSeconds, 2.0);
    }
    // t = 1.0 exactly: STEP takes key 1 (90°).
    {
        auto r = posed(path, 1.0);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        expectPose(r.value(), handPosed({{2, 0, 0}}, M_PI / 2, {{2, 2, 2}}), "t=1");
    }
    // t = 1.5: translation (2,2,0); STEP still key 1; scale 2 (zero tangents).
    {
        auto r = posed(path, 1.5);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        expectPose(r.value(), handPosed({{2, 2, 0}}, M_PI / 2, {{2, 2, 2}}), "t=1.5");
        const GltfScene& s = r.value();
        EXPECT_NEAR(s.posedBounds.min[0], 0.0, 1e-5);
        EXPECT_NEAR(s.posedBounds.max[0], 2.0, 1e-5);
        EXPECT_NEAR(s.posedBounds.max[1], 4.0, 1e-5);
    }
    // A LINEAR rotation is slerped: 45° at t = 0.5.
    {
        AnimatedModel m;
        m.rotInterp = "LINEAR";
        auto r = posed(m.write(dir, "slerp"), 0.5);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        expectPose(r.value(), handPosed({{1, 0, 0}}, M_PI / 4, {{1.625, 1.5, 1.625}}), "slerp t=0.5");
        // ... and between 90° and 180° too (t = 1.25: 112.5°).
        auto r2 = posed(dir.file("slerp.gltf"), 1.25);
        ASSERT_TRUE(r2.isOk());
        expectPose(r2.value(), handPosed({{2, 1, 0}}, M_PI * 0.625, {{2, 2, 2}}), "slerp t=1.25");
        // The other sign of the same key takes the same (shortest) arc.
        m.lastRotationSign = -1;
        auto r3 = posed(m.write(dir, "slerpneg"), 1.25);
        ASSERT_TRUE(r3.isOk());
        expectPose(r3.value(), handPosed({{2, 1, 0}}, M_PI * 0.625, {{2, 2, 2}}), "slerp t=1.25, key 2 negated");
    }
}

TEST(GltfPose, RestFieldsAreUnchangedAndTimeZeroIsTheRestPose) {
    ScratchDir dir;
    const std::string path = AnimatedModel{}.write(dir, "anim");
    auto rest = loadGltfScene(path);
    auto r = posed(path, 0.0);
    ASSERT_TRUE(rest.isOk()) << rest.status().message();
    ASSERT_TRUE(r.isOk()) << r.status().message();
    const GltfPrimitive& a = rest.value().primitives[0];
    const GltfPrimitive& b = r.value().primitives[0];
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_EQ(rest.value().meshFingerprint, r.value().meshFingerprint);
    EXPECT_TRUE(a.posedPositions.empty());
    EXPECT_EQ(b.posedPositions, b.mesh.positions);  // the animation starts at the rest TRS
    EXPECT_FALSE(r.value().poseClamped);
    // Unposed: posedBounds is the rest bounds.
    EXPECT_EQ(rest.value().posedBounds.min, rest.value().bounds.min);
    EXPECT_EQ(rest.value().posedBounds.max, rest.value().bounds.max);
}

TEST(GltfPose, TimesOutsideTheAnimationAreClampedAndReported) {
    ScratchDir dir;
    const std::string path = AnimatedModel{}.write(dir, "anim");
    auto late = posed(path, 5.0);
    auto end = posed(path, 2.0);
    auto early = posed(path, -1.0);
    ASSERT_TRUE(late.isOk() && end.isOk() && early.isOk());
    EXPECT_TRUE(late.value().poseClamped);
    EXPECT_FALSE(end.value().poseClamped);
    EXPECT_TRUE(early.value().poseClamped);
    EXPECT_EQ(late.value().primitives[0].posedPositions, end.value().primitives[0].posedPositions);
    expectPose(late.value(), handPosed({{2, 4, 0}}, M_PI, {{2, 2, 2}}), "t=5 clamped to 2");
    EXPECT_EQ(early.value().primitives[0].posedPositions, early.value().primitives[0].mesh.positions);
    EXPECT_DOUBLE_EQ(late.value().animationSeconds, 2.0);

    GltfLoadOptions nan;
    nan.poseSeconds = std::numeric_limits<double>::quiet_NaN();
    auto bad = loadGltfScene(path, nan);
    ASSERT_FALSE(bad.isOk());
    EXPECT_EQ(bad.status().code(), Errc::InvalidArgument);
}

TEST(GltfPose, CamerasAreReadAndPlacedByTheirNodes) {
    ScratchDir dir;
    const std::string path = AnimatedModel{}.write(dir, "anim");
    auto rest = loadGltfScene(path);
    ASSERT_TRUE(rest.isOk()) << rest.status().message();
    ASSERT_EQ(rest.value().cameras.size(), 1u);
    const GltfCamera& c = rest.value().cameras[0];
    EXPECT_EQ(c.name, "shot");
    EXPECT_EQ(c.index, 0);
    EXPECT_EQ(c.node, 2);
    EXPECT_TRUE(c.perspective);
    EXPECT_DOUBLE_EQ(c.yfov, 0.8);
    EXPECT_DOUBLE_EQ(c.aspectRatio, 0.0);
    EXPECT_DOUBLE_EQ(c.znear, 0.1);
    EXPECT_DOUBLE_EQ(c.zfar, 0.0);
    // Rest: node 0 is the identity, node 2 turned 90° about y looks down -x.
    expectNear(c.position, {{0, 0, 15}}, 1e-9, "rest position");
    expectNear(c.forward, {{-1, 0, 0}}, 1e-9, "rest forward");
    expectNear(c.up, {{0, 1, 0}}, 1e-9, "rest up");
    // Posed at 1.5 s: node 0 = T(2,2,0) R(90° z) S(2).
    auto p = posed(path, 1.5);
    ASSERT_TRUE(p.isOk());
    ASSERT_EQ(p.value().cameras.size(), 1u);
    const GltfCamera& pc = p.value().cameras[0];
    expectNear(pc.position, {{2, 2, 25}}, 1e-6, "posed position");
    expectNear(pc.forward, {{0, -1, 0}}, 1e-6, "posed forward");
    expectNear(pc.up, {{-1, 0, 0}}, 1e-6, "posed up");
}

TEST(GltfPose, MultiUvTestCameraLooksAtTheModel) {
    const std::string path = assetPath("MultiUVTest");
    if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
    auto r = loadGltfScene(path);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    ASSERT_EQ(r.value().cameras.size(), 1u);
    const GltfCamera& c = r.value().cameras[0];
    EXPECT_EQ(c.name, "Camera");
    EXPECT_EQ(c.node, 0);
    EXPECT_TRUE(c.perspective);
    EXPECT_NEAR(c.aspectRatio, 16.0 / 9.0, 1e-9);
    EXPECT_NEAR(c.yfov, 0.50338, 1e-5);
    EXPECT_DOUBLE_EQ(c.zfar, 100.0);
    // Blender's default camera (node 1 at (7.48, 5.34, 6.51), its child
    // Correction_Camera turned -90° about x) looks at the cube at the origin.
    expectNear(c.position, {{7.481131553649902, 5.34366512298584, 6.5076398849487305}}, 1e-6, "position");
    const double len =
        std::sqrt(c.position[0] * c.position[0] + c.position[1] * c.position[1] + c.position[2] * c.position[2]);
    const double toOrigin =
        -(c.forward[0] * c.position[0] + c.forward[1] * c.position[1] + c.forward[2] * c.position[2]) / len;
    EXPECT_GT(toOrigin, 0.95);
    EXPECT_NEAR(c.forward[0] * c.up[0] + c.forward[1] * c.up[1] + c.forward[2] * c.up[2], 0.0, 1e-9);
    EXPECT_GT(c.up[1], 0.5) << "y is up";
}

void expectAnimationError(const std::string& path, const std::string& needle) {
    auto rest = loadGltfScene(path);
    EXPECT_TRUE(rest.isOk()) << "the rest load ignores animations: " << rest.status().message();
    auto r = posed(path, 0.5);
    ASSERT_FALSE(r.isOk()) << needle;
    EXPECT_EQ(r.status().code(), Errc::InvalidData) << r.status().message();
    const std::string m = r.status().message();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(path, 0), 0u) << m;
    EXPECT_NE(m.find("animation 0 'move' channel 0"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
}

TEST(GltfPose, MalformedAnimationDataIsRefusedWithOneLine) {
    ScratchDir dir;
    {
        AnimatedModel m;
        m.translationSampler = 7;
        expectAnimationError(m.write(dir, "sampler"), "sampler 7 does not exist");
    }
    {
        AnimatedModel m;
        m.translationOutputCount = 2;
        expectAnimationError(m.write(dir, "count"), "per key");
    }
    {
        AnimatedModel m;
        m.times = {0, 1, 1};
        expectAnimationError(m.write(dir, "times"), "not strictly increasing");
    }
    {
        AnimatedModel m;
        m.translationX1 = std::numeric_limits<float>::quiet_NaN();
        expectAnimationError(m.write(dir, "nan"), "not finite");
    }
    {
        AnimatedModel m;
        m.times = {0, std::numeric_limits<float>::quiet_NaN(), 2};
        expectAnimationError(m.write(dir, "nantime"), "not finite");
    }
}

/// Copies asset `name` into `dir` with its animations removed, so every joint sits at its rest transform.
std::string withoutAnimations(const std::string& name, const ScratchDir& dir) {
    const fs::path src = fs::path(assetPath(name)).parent_path();
    for (const auto& e : fs::directory_iterator(src)) fs::copy_file(e.path(), fs::path(dir.path) / e.path().filename());
    const std::string path = dir.file(name + ".gltf");
    std::ifstream in(path);
    Json j = Json::parse(in);
    j.erase("animations");
    writeFile(path, j.dump());
    return path;
}

void checkSkinnedModel(const std::string& name, double t) {
    const std::string path = assetPath(name);
    if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
    auto r = posed(path, t);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    const GltfScene& s = r.value();
    EXPECT_GT(s.animationSeconds, t);
    EXPECT_FALSE(s.poseClamped);
    double maxMove = 0;
    size_t vertices = 0;
    for (const GltfPrimitive& p : s.primitives) {
        ASSERT_EQ(p.posedPositions.size(), p.mesh.positions.size());
        EXPECT_EQ(p.posedNormals.size(), p.mesh.normals.size());
        for (size_t i = 0; i < p.posedPositions.size(); ++i) {
            for (size_t c = 0; c < 3; ++c) {
                ASSERT_TRUE(std::isfinite(p.posedPositions[i][c]));
                maxMove = std::max(maxMove, std::fabs(double(p.posedPositions[i][c]) - p.mesh.positions[i][c]));
            }
            ++vertices;
        }
        for (const auto& n : p.posedNormals)
            EXPECT_NEAR(std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]), 1.0, 1e-4);
    }
    const double diag =
        std::sqrt(s.bounds.extent()[0] * s.bounds.extent()[0] + s.bounds.extent()[1] * s.bounds.extent()[1] +
                  s.bounds.extent()[2] * s.bounds.extent()[2]);
    EXPECT_GT(maxMove, 0.01 * diag) << name << " posed at " << t << " s moves no vertex";
    ASSERT_FALSE(s.posedBounds.empty());
    for (size_t c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(s.posedBounds.min[c]) && std::isfinite(s.posedBounds.max[c]));
        // A posed figure stays about its own size.
        EXPECT_LT(s.posedBounds.extent()[c], 2 * diag);
    }
    std::cout << "[ measure ] " << name << " at " << t << " s: " << vertices << " vertices, animation "
              << s.animationSeconds << " s, max vertex move " << maxMove << " (rest diagonal " << diag << ")\n";

    // Joints at their rest transforms: the posed path gives the rest pose exactly.
    ScratchDir dir;
    auto still = posed(withoutAnimations(name, dir), t);
    ASSERT_TRUE(still.isOk()) << still.status().message();
    EXPECT_DOUBLE_EQ(still.value().animationSeconds, 0.0);
    EXPECT_TRUE(still.value().poseClamped);  // t > 0 with no animation
    for (const GltfPrimitive& p : still.value().primitives) {
        EXPECT_EQ(p.posedPositions, p.mesh.positions);
        EXPECT_EQ(p.posedNormals, p.mesh.normals);
    }
    EXPECT_EQ(still.value().meshFingerprint, s.meshFingerprint);
}

TEST(GltfPose, CesiumManPosedAtOneSecond) { checkSkinnedModel("CesiumMan", 1.0); }
TEST(GltfPose, RiggedFigurePosedAtOneSecond) { checkSkinnedModel("RiggedFigure", 1.0); }

}  // namespace
