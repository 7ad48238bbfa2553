// Tangents of glTF primitives in texture space (formats/gltf/gltf_tangents.cpp
// through loadGltfScene): the file's TANGENT under mirroring and rotating
// nodes, generated tangents (UV handedness, mirrored islands, mirror seams,
// KHR_texture_transform, degenerate UVs), the two agreeing, bad TANGENT data
// and WaterBottle's tangents (unit, and the generated ones agreeing with its file's).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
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

const double kS45 = std::sqrt(0.5);
const double kPi = 3.14159265358979323846;

/// One primitive's vertex data, written as a glTF with an external buffer.
/// The material (index 0) has a base colour map and, unless `normalTexture`
/// is null, a normal map; the image files are named, never read.
struct Model {
    std::vector<float> positions;  // xyz per vertex
    std::vector<float> normals;    // empty, or xyz per vertex
    std::vector<float> uvs;        // uv per vertex
    std::vector<float> tangents;   // empty, or xyzw per vertex
    std::vector<uint16_t> indices;
    Json node = Json::object();  // the mesh's node, "mesh" added
    Json normalTexture = Json{{"index", 1}};
    std::string tangentType = "VEC4";
    int tangentCount = -1;          // -1: one per vertex
    bool byteTangents = false;      // TANGENT as normalized BYTE (round(127 v)), not FLOAT
    bool meshQuantization = false;  // the file uses KHR_mesh_quantization

    size_t vertexCount() const { return positions.size() / 3; }

    void write(const std::string& path) const {
        std::string bin;
        Json views = Json::array(), accessors = Json::array(), attributes = Json::object();
        auto add = [&](const void* data, size_t bytes, int componentType, const std::string& type, size_t count,
                       bool normalized = false) {
            while (bin.size() % 4) bin.push_back('\0');
            views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}});
            bin.append(static_cast<const char*>(data), bytes);
            accessors.push_back({{"bufferView", views.size() - 1},
                                 {"componentType", componentType},
                                 {"type", type},
                                 {"count", count}});
            if (normalized) accessors.back()["normalized"] = true;
            return accessors.size() - 1;
        };
        const size_t n = vertexCount();
        attributes["POSITION"] = add(positions.data(), positions.size() * 4, 5126, "VEC3", n);
        if (!normals.empty()) attributes["NORMAL"] = add(normals.data(), normals.size() * 4, 5126, "VEC3", n);
        attributes["TEXCOORD_0"] = add(uvs.data(), uvs.size() * 4, 5126, "VEC2", n);
        const size_t tangentElements = tangentCount < 0 ? n : static_cast<size_t>(tangentCount);
        std::vector<int8_t> quantized;
        for (float t : tangents) quantized.push_back(static_cast<int8_t>(std::lround(127 * t)));
        if (!tangents.empty() && byteTangents)
            attributes["TANGENT"] = add(quantized.data(), quantized.size(), 5120, tangentType, tangentElements, true);
        else if (!tangents.empty())
            attributes["TANGENT"] = add(tangents.data(), tangents.size() * 4, 5126, tangentType, tangentElements);
        const size_t idx = add(indices.data(), indices.size() * 2, 5123, "SCALAR", indices.size());
        Json material = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
        if (!normalTexture.is_null()) material["normalTexture"] = normalTexture;
        Json n0 = node;
        n0["mesh"] = 0;
        Json doc = {{"asset", {{"version", "2.0"}}},
                    {"scene", 0},
                    {"scenes", {{{"nodes", {0}}}}},
                    {"nodes", {n0}},
                    {"meshes", {{{"primitives", {{{"attributes", attributes}, {"indices", idx}, {"material", 0}}}}}}},
                    {"materials", {material}},
                    {"textures", {{{"source", 0}}, {{"source", 1}}}},
                    {"images", {{{"uri", "base.png"}}, {{"uri", "normal.png"}}}},
                    {"accessors", accessors},
                    {"bufferViews", views},
                    {"buffers", {{{"uri", fs::path(path).stem().string() + ".bin"}, {"byteLength", bin.size()}}}}};
        doc["extensionsUsed"] = Json::array();
        if (normalTexture.contains("extensions")) doc["extensionsUsed"].push_back("KHR_texture_transform");
        if (meshQuantization) doc["extensionsUsed"].push_back("KHR_mesh_quantization");
        std::ofstream(fs::path(path).replace_extension(".bin"), std::ios::binary) << bin;
        std::ofstream(path) << doc.dump();
    }
};

/// The unit square in z = 0 facing +z, normals +z, UV u = x, v = 1 - y (v
/// along -y, glTF's image-down), TANGENT (1, 0, 0, 1) unless `withTangents`
/// is false.
Model square(bool withTangents) {
    Model m;
    m.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    m.uvs = {0, 1, 1, 1, 1, 0, 0, 0};
    if (withTangents) m.tangents = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

GltfScene load(const ScratchDir& dir, const Model& m, const std::string& name) {
    const std::string path = dir.file(name + ".gltf");
    m.write(path);
    Result<GltfScene> r = loadGltfScene(path);
    EXPECT_TRUE(r.isOk()) << name << ": " << r.status().message();
    return r.isOk() ? std::move(r.value()) : GltfScene{};
}

V3 xyz(const std::array<float, 4>& t) { return {t[0], t[1], t[2]}; }
V3 toV3(const std::array<float, 3>& v) { return {v[0], v[1], v[2]}; }
V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double len(const V3& a) { return std::sqrt(dot(a, a)); }

/// The bitangent w · cross(normal, tangent) of vertex `v`.
V3 bitangent(const GltfPrimitive& p, size_t v) {
    const V3 b = cross(toV3(p.mesh.normals[v]), xyz(p.tangents[v]));
    const double w = p.tangents[v][3];
    return {w * b[0], w * b[1], w * b[2]};
}

void expectNear(const V3& got, const V3& want, double tol, const std::string& what) {
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << what << " component " << k;
}

/// Every vertex has tangent `t`, handedness `w`, normal `n` and bitangent `b`.
void expectFrame(const GltfScene& s, const V3& t, double w, const V3& n, const V3& b, const std::string& what) {
    ASSERT_EQ(s.primitives.size(), 1u) << what;
    const GltfPrimitive& p = s.primitives[0];
    ASSERT_EQ(p.tangents.size(), p.mesh.positions.size()) << what;
    for (size_t v = 0; v < p.tangents.size(); ++v) {
        const std::string at = what + " vertex " + std::to_string(v);
        expectNear(xyz(p.tangents[v]), t, 1e-6, at + " tangent");
        EXPECT_EQ(p.tangents[v][3], w) << at;
        expectNear(toV3(p.mesh.normals[v]), n, 1e-6, at + " normal");
        expectNear(bitangent(p, v), b, 1e-6, at + " bitangent");
    }
}

TEST(GltfTangents, FileTangentsFollowTheNodeAndFlipUnderMirrors) {
    ScratchDir dir;
    // The local frame: T +x, B +y, N +z. Each node's expected frame is that
    // frame carried by its matrix M: T' = M·T, N' = M^-T·N, B' = M·B.
    Model m = square(true);
    m.node = {{"scale", {-1, 1, 1}}};
    expectFrame(load(dir, m, "mirror"), {-1, 0, 0}, -1, {0, 0, 1}, {0, 1, 0}, "scale (-1, 1, 1)");
    m.node = {{"rotation", {0, 0, kS45, kS45}}};  // 90° about z
    expectFrame(load(dir, m, "rotz"), {0, 1, 0}, 1, {0, 0, 1}, {-1, 0, 0}, "90° about z");
    m.node = {{"rotation", {kS45, 0, 0, kS45}}, {"scale", {-1, 3, 1}}};  // a mirror, a stretch, then 90° about x
    expectFrame(load(dir, m, "rotx"), {-1, 0, 0}, -1, {0, -1, 0}, {0, 0, 1}, "(-1, 3, 1) then 90° about x");
    m.node = {{"scale", {2, 0.5, 4}}};  // no mirror: w kept
    expectFrame(load(dir, m, "stretch"), {1, 0, 0}, 1, {0, 0, 1}, {0, 1, 0}, "scale (2, 0.5, 4)");

    // A tangent off the surface, of length 2, handedness -1: made orthogonal and unit.
    m = square(true);
    for (size_t v = 0; v < 4; ++v) {
        m.tangents[4 * v + 0] = 2.0f * 0.8f;
        m.tangents[4 * v + 2] = 2.0f * 0.6f;
        m.tangents[4 * v + 3] = -1;
    }
    m.node = {{"rotation", {0, 0, kS45, kS45}}};
    expectFrame(load(dir, m, "tilted"), {0, 1, 0}, -1, {0, 0, 1}, {1, 0, 0}, "tilted tangent");
    // Read even without a normal map.
    m.normalTexture = nullptr;
    EXPECT_EQ(load(dir, m, "nomap").primitives.at(0).tangents.size(), 4u);

    // KHR_mesh_quantization's normalized BYTE tangents.
    m = square(true);
    m.byteTangents = m.meshQuantization = true;
    m.node = {{"scale", {-1, 1, 1}}};
    expectFrame(load(dir, m, "bytes"), {-1, 0, 0}, -1, {0, 0, 1}, {0, 1, 0}, "normalized BYTE");
}

TEST(GltfTangents, GeneratedTangentsFollowTheUvLayout) {
    ScratchDir dir;
    Model m = square(false);
    // u along +x, v along -y: T = +x, and image-up (-v) = +y = w·cross(N, T).
    expectFrame(load(dir, m, "plane"), {1, 0, 0}, 1, {0, 0, 1}, {0, 1, 0}, "u +x, v -y");
    // A mirrored island (u along -x): w flips, the bitangent is still +y.
    Model mirrored = m;
    mirrored.uvs = {1, 1, 0, 1, 0, 0, 1, 0};
    expectFrame(load(dir, mirrored, "island"), {-1, 0, 0}, -1, {0, 0, 1}, {0, 1, 0}, "u -x");
    // v along +y (the image upside down): image-up is -y.
    Model flipped = m;
    flipped.uvs = {0, 0, 1, 0, 1, 1, 0, 1};
    expectFrame(load(dir, flipped, "flipped"), {1, 0, 0}, -1, {0, 0, 1}, {0, -1, 0}, "u +x, v +y");
    // KHR_texture_transform's rotation by 90°: u' = v = 1 - y, v' = -u = -x,
    // so T = dP/du' = -y and image-up -dP/dv' = +x.
    Model rotated = m;
    rotated.normalTexture = {{"index", 1}, {"extensions", {{"KHR_texture_transform", {{"rotation", kPi / 2}}}}}};
    expectFrame(load(dir, rotated, "rotated"), {0, -1, 0}, 1, {0, 0, 1}, {1, 0, 0}, "rotation 90°");
    // Only the normal map's transform counts: the base colour map has none, and
    // a transform's scale of (2, 1) and offset change nothing here.
    rotated.normalTexture = {{"index", 1},
                             {"extensions", {{"KHR_texture_transform", {{"scale", {2, 1}}, {"offset", {0.3, 0.1}}}}}}};
    expectFrame(load(dir, rotated, "scaled"), {1, 0, 0}, 1, {0, 0, 1}, {0, 1, 0}, "scale and offset");
    // No NORMAL: orthogonal to the geometric normal.
    Model bare = m;
    bare.normals.clear();
    const GltfScene s = load(dir, bare, "bare");
    ASSERT_EQ(s.primitives.at(0).tangents.size(), 4u);
    for (const auto& t : s.primitives[0].tangents) {
        expectNear(xyz(t), {1, 0, 0}, 1e-6, "no NORMAL");
        EXPECT_EQ(t[3], 1.0f);
    }
    // No normal map and no TANGENT: no tangents.
    Model plain = m;
    plain.normalTexture = nullptr;
    EXPECT_TRUE(load(dir, plain, "plain").primitives.at(0).tangents.empty());
}

TEST(GltfTangents, GeneratedTangentsNeedNoFlipUnderAMirroringNode) {
    // The node mirrors; the generated tangents in texture space agree with
    // the file's TANGENT carried by the node (w flipped by the reader).
    ScratchDir dir;
    for (const Json& node : {Json{{"scale", {-1, 1, 1}}}, Json{{"scale", {1, 1, -1}}},
                             Json{{"rotation", {0, kS45, 0, kS45}}, {"scale", {1, -2, 1}}}}) {
        Model file = square(true);
        file.node = node;
        Model generated = square(false);
        generated.node = node;
        const GltfScene a = load(dir, file, "file");
        const GltfScene b = load(dir, generated, "generated");
        ASSERT_EQ(a.primitives.at(0).tangents.size(), 4u);
        ASSERT_EQ(b.primitives.at(0).tangents.size(), 4u);
        for (size_t v = 0; v < 4; ++v) {
            expectNear(xyz(b.primitives[0].tangents[v]), xyz(a.primitives[0].tangents[v]), 1e-6, node.dump());
            EXPECT_EQ(b.primitives[0].tangents[v][3], a.primitives[0].tangents[v][3]) << node.dump();
            EXPECT_EQ(a.primitives[0].tangents[v][3], -1.0f) << node.dump();
        }
    }
}

TEST(GltfTangents, AMirrorSeamThatIsNotSplitTakesTheLargerSide) {
    // x in [-1, 0]: u = 0.5 + x / 2 (u along +x); x in [0, 0.25]: u = 0.5 - x / 2
    // (a mirrored island, a quarter of the area). The seam's vertices x = 0
    // are shared: each has more area on the left.
    Model m;
    m.positions = {-1, 0, 0, 0, 0, 0, 0, 1, 0, -1, 1, 0, 0.25f, 0, 0, 0.25f, 1, 0};
    m.normals.clear();
    for (int v = 0; v < 6; ++v) m.normals.insert(m.normals.end(), {0, 0, 1});
    m.uvs = {0, 1, 0.5f, 1, 0.5f, 0.5f, 0, 0.5f, 0.375f, 1, 0.375f, 0.5f};
    m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    ScratchDir dir;
    const GltfScene s = load(dir, m, "seam");
    const GltfPrimitive& p = s.primitives.at(0);
    ASSERT_EQ(p.tangents.size(), 6u);
    for (size_t v : {0u, 1u, 2u, 3u}) {  // the left side and the seam: w = +1
        expectNear(xyz(p.tangents[v]), {1, 0, 0}, 1e-6, "vertex " + std::to_string(v));
        EXPECT_EQ(p.tangents[v][3], 1.0f) << v;
    }
    for (size_t v : {4u, 5u}) {  // only on the mirrored island
        expectNear(xyz(p.tangents[v]), {-1, 0, 0}, 1e-6, "vertex " + std::to_string(v));
        EXPECT_EQ(p.tangents[v][3], -1.0f) << v;
    }
    for (size_t v = 0; v < 6; ++v) expectNear(bitangent(p, v), {0, 1, 0}, 1e-6, "bitangent " + std::to_string(v));
}

TEST(GltfTangents, DegenerateUvsGiveAUnitTangentOrthogonalToTheNormal) {
    Model m = square(false);
    m.uvs = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    const double c = std::sqrt(1.0 / 3.0);
    for (size_t v = 0; v < 4; ++v) {  // a tilted normal: the fallback is not just an axis
        m.normals[3 * v + 0] = static_cast<float>(c);
        m.normals[3 * v + 1] = static_cast<float>(c);
        m.normals[3 * v + 2] = static_cast<float>(c);
    }
    ScratchDir dir;
    const GltfScene s = load(dir, m, "degenerate");
    const GltfPrimitive& p = s.primitives.at(0);
    ASSERT_EQ(p.tangents.size(), 4u);
    for (size_t v = 0; v < 4; ++v) {
        EXPECT_NEAR(len(xyz(p.tangents[v])), 1.0, 1e-6);
        EXPECT_NEAR(dot(xyz(p.tangents[v]), toV3(p.mesh.normals[v])), 0.0, 1e-6);
        EXPECT_EQ(p.tangents[v][3], 1.0f);
    }
}

/// A curved 9 x 9 vertex sheet: z = 0.3 (x² - y²) over [-1, 1]², its analytic
/// normals, a UV layout that is neither aligned nor uniform.
Model saddle() {
    Model m;
    const int k = 9;
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            const double x = -1 + 2.0 * i / (k - 1), y = -1 + 2.0 * j / (k - 1);
            m.positions.insert(m.positions.end(), {float(x), float(y), float(0.3 * (x * x - y * y))});
            const V3 n{-0.6 * x, 0.6 * y, 1};
            const double l = len(n);
            m.normals.insert(m.normals.end(), {float(n[0] / l), float(n[1] / l), float(n[2] / l)});
            m.uvs.insert(m.uvs.end(), {float(0.5 + 0.4 * x + 0.1 * y * y), float(0.5 - 0.3 * y + 0.15 * x)});
        }
    for (int j = 0; j + 1 < k; ++j)
        for (int i = 0; i + 1 < k; ++i) {
            const auto a = static_cast<uint16_t>(j * k + i), b = static_cast<uint16_t>(a + 1),
                       c = static_cast<uint16_t>(a + k + 1), d = static_cast<uint16_t>(a + k);
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        }
    return m;
}

TEST(GltfTangents, GeneratedAndFileTangentsAgree) {
    // The sheet's generated tangents, written as its TANGENT (by the same
    // rule), read back under nodes that rotate, scale uniformly and mirror:
    // they agree with the tangents generated there.
    ScratchDir dir;
    const GltfScene rest = load(dir, saddle(), "rest");
    const auto& generated = rest.primitives.at(0).tangents;
    ASSERT_EQ(generated.size(), 81u);
    Model withTangents = saddle();
    for (const auto& t : generated) withTangents.tangents.insert(withTangents.tangents.end(), t.begin(), t.end());
    size_t negative = 0;
    for (const auto& t : generated) negative += t[3] < 0;
    EXPECT_EQ(negative, 0u) << "u along +x, image-up along +y: right-handed everywhere";
    for (const Json& node : {Json::object(), Json{{"rotation", {0.2, 0.4, 0.1, 0.889}}, {"scale", {2, 2, 2}}},
                             Json{{"rotation", {0.5, -0.1, 0.3, 0.806}}, {"scale", {-1.5, 1.5, 1.5}}}}) {
        Model a = withTangents, b = saddle();
        a.node = b.node = node;
        const GltfScene read = load(dir, a, "read");
        const GltfScene made = load(dir, b, "made");
        const auto& tr = read.primitives.at(0).tangents;
        const auto& tm = made.primitives.at(0).tangents;
        ASSERT_EQ(tr.size(), 81u);
        ASSERT_EQ(tm.size(), 81u);
        const bool mirrored = node.contains("scale") && node["scale"][0].get<double>() < 0;
        for (size_t v = 0; v < 81; ++v) {
            expectNear(xyz(tr[v]), xyz(tm[v]), 1e-5, node.dump() + " vertex " + std::to_string(v));
            EXPECT_EQ(tr[v][3], tm[v][3]) << node.dump() << " vertex " << v;
            EXPECT_EQ(tr[v][3], mirrored ? -1.0f : 1.0f) << node.dump() << " vertex " << v;
            EXPECT_NEAR(dot(xyz(tm[v]), toV3(made.primitives[0].mesh.normals[v])), 0.0, 1e-6);
            EXPECT_NEAR(len(xyz(tm[v])), 1.0, 1e-6);
        }
    }
}

void expectRefused(const ScratchDir& dir, const Model& m, const std::string& name, const std::string& words) {
    const std::string path = dir.file(name + ".gltf");
    m.write(path);
    const Result<GltfScene> r = loadGltfScene(path);
    ASSERT_FALSE(r.isOk()) << name;
    EXPECT_EQ(r.status().code(), Errc::InvalidData) << r.status().message();
    const std::string msg = r.status().message();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind(path + ": mesh 0 primitive 0: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(words), std::string::npos) << msg;
}

TEST(GltfTangents, BadTangentsAreRefusedWithOneLine) {
    ScratchDir dir;
    Model m = square(true);
    m.tangentType = "VEC3";
    expectRefused(dir, m, "vec3", "TANGENT: accessor 3 is not VEC4");
    m = square(true);
    m.tangentCount = 3;
    expectRefused(dir, m, "count", "TANGENT is not VEC4 with one per vertex");
    m = square(true);
    m.tangents[9] = std::numeric_limits<float>::quiet_NaN();
    expectRefused(dir, m, "nan", "TANGENT of vertex 2 is not finite");
    m = square(true);
    m.tangents[15] = std::numeric_limits<float>::infinity();  // w
    expectRefused(dir, m, "inf", "TANGENT of vertex 3 is not finite");
    m = square(true);
    m.tangents[4] = 0;
    expectRefused(dir, m, "zero", "TANGENT of vertex 1 has zero length");
    m = square(true);
    m.byteTangents = true;  // without KHR_mesh_quantization
    expectRefused(dir, m, "bytes", "TANGENT: accessor 3 is normalized BYTE, not FLOAT");
}

TEST(GltfTangents, WaterBottleHasUnitTangentsOnEveryVertex) {
    const std::string path = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/WaterBottle/WaterBottle.gltf";
    if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
    Result<GltfScene> r = loadGltfScene(path);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    ASSERT_FALSE(r->primitives.empty());
    const GltfMaterial& mat = r->materials.at(static_cast<size_t>(r->primitives[0].material));
    ASSERT_NE(mat.map(GltfMapRole::Normal), nullptr);
    EXPECT_EQ(fs::path(mat.normal->imagePath).filename(), "WaterBottle_normal.png");
    for (const GltfPrimitive& p : r->primitives) {
        ASSERT_EQ(p.tangents.size(), p.mesh.positions.size());
        ASSERT_EQ(p.mesh.normals.size(), p.mesh.positions.size());
        for (size_t v = 0; v < p.tangents.size(); ++v) {
            ASSERT_NEAR(len(xyz(p.tangents[v])), 1.0, 1e-5) << "vertex " << v;
            ASSERT_NEAR(dot(xyz(p.tangents[v]), toV3(p.mesh.normals[v])), 0.0, 1e-5) << "vertex " << v;
            ASSERT_TRUE(p.tangents[v][3] == 1.0f || p.tangents[v][3] == -1.0f) << "vertex " << v;
        }
    }
}

TEST(GltfTangents, GeneratedTangentsAgreeWithTheSampleModelsFiles) {
    // The TANGENT of sample models with normal maps (their exporters'
    // MikkTSpace) against the tangents generated from the same meshes without
    // it: the conventions (dP/du, image-up bitangent, handedness) are the
    // same, so nearly every vertex agrees. SheenCloth's normal map reads its
    // UVs through KHR_texture_transform scale (30, -30), a mirror in v that
    // its TANGENT (apparently made from the raw UVs) leaves out and the
    // generated tangents take in: the same xyz, every w the opposite.
    int found = 0;
    for (const std::string name : {"WaterBottle", "Avocado", "FlightHelmet", "SheenCloth"}) {
        const std::string folder = std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name;
        if (!fs::exists(folder + "/" + name + ".gltf")) continue;
        ++found;
        ScratchDir dir;
        fs::copy_file(folder + "/" + name + ".bin", dir.file(name + ".bin"));
        Json doc = Json::parse(std::ifstream(folder + "/" + name + ".gltf"));
        for (Json& mesh : doc["meshes"])
            for (Json& prim : mesh["primitives"]) prim["attributes"].erase("TANGENT");
        std::ofstream(dir.file("generated.gltf")) << doc.dump();
        Result<GltfScene> file = loadGltfScene(folder + "/" + name + ".gltf");
        Result<GltfScene> made = loadGltfScene(dir.file("generated.gltf"));
        ASSERT_TRUE(file.isOk()) << file.status().message();
        ASSERT_TRUE(made.isOk()) << made.status().message();
        ASSERT_EQ(file->primitives.size(), made->primitives.size());
        size_t vertices = 0, close = 0, sameHand = 0;
        for (size_t i = 0; i < file->primitives.size(); ++i) {
            const auto& a = file->primitives[i].tangents;
            const auto& b = made->primitives[i].tangents;
            ASSERT_EQ(a.size(), b.size()) << name;
            for (size_t v = 0; v < a.size(); ++v) {
                ++vertices;
                close += dot(xyz(a[v]), xyz(b[v])) > 0.9;
                sameHand += a[v][3] == b[v][3];
            }
        }
        std::printf("%s: %zu vertices, %zu tangents within 26°, %zu with the same w\n", name.c_str(), vertices, close,
                    sameHand);
        EXPECT_GT(vertices, 0u) << name;
        EXPECT_GE(close, vertices * 95 / 100) << name;
        if (name == "SheenCloth")
            EXPECT_EQ(sameHand, 0u) << name;
        else
            EXPECT_GE(sameHand, vertices * 99 / 100) << name;
    }
    if (found == 0) GTEST_SKIP() << "no shared assets";
}

}  // namespace
