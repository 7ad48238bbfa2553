// The glTF input adapter (formats/gltf/gltf_read.cpp): real sample models,
// the generated sample asset's round trip, and bad input.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/gltf_write.h"
#include "octex/sample_asset.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;

std::string assetPath(const std::string& name) {
    return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name + "/" + name + ".gltf";
}

#define LOAD_ASSET_OR_SKIP(var, name)                                           \
    if (!fs::exists(assetPath(name))) GTEST_SKIP() << "no " << assetPath(name); \
    Result<GltfScene> var##_r = loadGltfScene(assetPath(name));                 \
    ASSERT_TRUE(var##_r.isOk()) << var##_r.status().message();                  \
    const GltfScene& var = var##_r.value()

using octex::test_support::ScratchDir;

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string floatBytes(const std::vector<float>& v) {
    std::string s(v.size() * 4, '\0');
    std::memcpy(s.data(), v.data(), s.size());
    return s;
}

/// A minimal glTF: one triangle (3 float VEC3 positions, 36 bytes) in an external buffer.
std::string minimalGltf(const std::string& uri, int byteLength = 36, int count = 3, int mode = 4) {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":)" +
           std::to_string(mode) + R"(}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":)" +
           std::to_string(count) + R"(,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":)" +
           std::to_string(byteLength) + R"(}],"buffers":[{"uri":")" + uri + R"(","byteLength":)" +
           std::to_string(byteLength) + "}]}";
}

const std::vector<float> kTriangle{0, 0, 0, 1, 0, 0, 0, 1, 0};

void expectOneLineError(const Result<GltfScene>& r, Errc code, const std::string& path) {
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), code) << r.status().message();
    EXPECT_EQ(r.status().message().find('\n'), std::string::npos) << r.status().message();
    EXPECT_EQ(r.status().message().rfind(path, 0), 0u) << r.status().message();
}

std::array<double, 3> faceNormal(const TriangleMesh& m, const std::array<uint32_t, 3>& t) {
    const auto& a = m.positions[t[0]];
    const auto& b = m.positions[t[1]];
    const auto& c = m.positions[t[2]];
    const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    return {{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]}};
}

TEST(GltfRead, EveryModelLoadsWithTheTableTriangleCounts) {
    const std::map<std::string, uint64_t> table{{"BoxTextured", 12},           {"Avocado", 682},
                                                {"FlightHelmet", 94722},       {"WaterBottle", 4510},
                                                {"CesiumMan", 4672},           {"RiggedFigure", 256},
                                                {"TwoSidedPlane", 2},          {"SheenCloth", 115200},
                                                {"TextureTransformTest", 18},  {"MultiUVTest", 12},
                                                {"TextureCoordinateTest", 10}, {"NegativeScaleTest", 3884}};
    int found = 0;
    for (const auto& [name, triangles] : table) {
        if (!fs::exists(assetPath(name))) continue;
        ++found;
        Result<GltfScene> r = loadGltfScene(assetPath(name));
        ASSERT_TRUE(r.isOk()) << name << ": " << r.status().message();
        // The table counts each glTF mesh once; instanced meshes appear once per node here.
        std::map<std::pair<int, int>, size_t> distinct;
        for (const GltfPrimitive& p : r->primitives)
            distinct[{p.meshIndex, p.primitiveIndex}] = p.mesh.triangles.size();
        uint64_t perMesh = 0;
        for (const auto& d : distinct) perMesh += d.second;
        EXPECT_EQ(perMesh, triangles) << name;
        EXPECT_GE(r->triangleCount(), triangles) << name;
        EXPECT_EQ(r->meshFingerprint.size(), 16u) << name;
        EXPECT_FALSE(r->bounds.empty()) << name;
        for (const GltfPrimitive& p : r->primitives) {
            EXPECT_TRUE(validateMesh(p.mesh).isOk()) << name;
            for (const auto& uv : p.uvSets) EXPECT_EQ(uv.size(), p.mesh.positions.size()) << name;
        }
        bool anyMap = false;
        for (const GltfMaterial& m : r->materials)
            anyMap = anyMap || m.baseColor || m.emissive || m.metallicRoughness || m.occlusion;
        EXPECT_EQ(anyMap, name != "RiggedFigure") << name;
    }
    if (found == 0) GTEST_SKIP() << "no shared assets";
}

TEST(GltfRead, LoadingTwiceGivesTheSameFingerprint) {
    LOAD_ASSET_OR_SKIP(a, "WaterBottle");
    Result<GltfScene> b = loadGltfScene(assetPath("WaterBottle"));
    ASSERT_TRUE(b.isOk());
    EXPECT_EQ(a.meshFingerprint, b->meshFingerprint);
    LOAD_ASSET_OR_SKIP(c, "Avocado");
    EXPECT_NE(a.meshFingerprint, c.meshFingerprint);
}

TEST(GltfRead, BoxTexturedBoundsAndMaterial) {
    LOAD_ASSET_OR_SKIP(s, "BoxTextured");
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(s.bounds.min[a], -0.5, 1e-6);
        EXPECT_NEAR(s.bounds.max[a], 0.5, 1e-6);
    }
    ASSERT_EQ(s.materials.size(), 1u);
    ASSERT_TRUE(s.materials[0].baseColor);
    const GltfTextureRef& t = *s.materials[0].baseColor;
    EXPECT_EQ(fs::path(t.imagePath).filename(), "CesiumLogoFlat.png");
    EXPECT_TRUE(fs::exists(t.imagePath));
    EXPECT_EQ(t.wrapS, kGltfWrapRepeat);
    EXPECT_EQ(t.wrapT, kGltfWrapRepeat);
    ASSERT_EQ(s.primitives.size(), 1u);
    ASSERT_EQ(s.primitives[0].uvSets.size(), 1u);
    float maxU = 0;
    for (const auto& uv : s.primitives[0].uvSets[0]) maxU = std::max(maxU, uv[0]);
    EXPECT_NEAR(maxU, 6.0f, 1e-3);
}

TEST(GltfRead, NegativeScaleNodesKeepOutwardNormals) {
    LOAD_ASSET_OR_SKIP(s, "NegativeScaleTest");
    const std::set<int> mirroredNodes{4, 6, 8, 11};  // odd number of negative-scale transforms on the path
    int mirroredPrimitives = 0;
    for (const GltfPrimitive& p : s.primitives) {
        ASSERT_FALSE(p.mesh.normals.empty());
        if (mirroredNodes.count(p.node)) ++mirroredPrimitives;
        size_t agree = 0, total = 0;
        for (const auto& t : p.mesh.triangles) {
            const auto f = faceNormal(p.mesh, t);
            if (std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) < 1e-12) continue;
            double d = 0;
            for (uint32_t v : t)
                for (int a = 0; a < 3; ++a) d += f[a] * p.mesh.normals[v][a];
            ++total;
            if (d > 0) ++agree;
        }
        EXPECT_GE(agree, total * 99 / 100) << "node " << p.node << " mesh " << p.meshIndex;
    }
    EXPECT_GE(mirroredPrimitives, 4);
}

TEST(GltfRead, CesiumManSkinnedRestPoseIsAnUprightFigure) {
    LOAD_ASSET_OR_SKIP(s, "CesiumMan");
    // The unskinned POSITION accessor spans x [-0.131, 0.181], y [-0.569, 0.569],
    // z [0, 1.507]; the node matrices (z up -> y up) map (x, y, z) to (y, z, x).
    const auto e = s.bounds.extent();
    EXPECT_NEAR(e[1], 1.507, 0.15) << "height";
    EXPECT_NEAR(s.bounds.min[1], 0.0, 0.1);
    EXPECT_NEAR(e[0], 1.138, 0.3);
    EXPECT_LT(e[2], 0.6);
    EXPECT_GT(e[1], e[0]);
    EXPECT_GT(e[1], e[2]);
}

TEST(GltfRead, MultiUvTestHasTwoUvSets) {
    LOAD_ASSET_OR_SKIP(s, "MultiUVTest");
    ASSERT_EQ(s.primitives.size(), 1u);
    EXPECT_EQ(s.primitives[0].uvSets.size(), 2u);
    ASSERT_EQ(s.materials.size(), 1u);
    ASSERT_TRUE(s.materials[0].emissive);
    EXPECT_EQ(s.materials[0].emissive->uvSet(), 1);
    EXPECT_EQ(s.materials[0].baseColor->uvSet(), 0);
    EXPECT_NE(s.primitives[0].uvSets[0], s.primitives[0].uvSets[1]);
}

TEST(GltfRead, TextureTransformAndClampAreRead) {
    LOAD_ASSET_OR_SKIP(s, "TextureTransformTest");
    ASSERT_GE(s.materials.size(), 9u);
    const GltfTextureRef* offsetU = s.materials[0].map(GltfMapRole::BaseColor);
    ASSERT_NE(offsetU, nullptr);
    ASSERT_TRUE(offsetU->transform);
    EXPECT_DOUBLE_EQ(offsetU->transform->offset[0], 0.5);
    EXPECT_DOUBLE_EQ(offsetU->transform->offset[1], 0.0);
    EXPECT_EQ(offsetU->wrapS, kGltfWrapClampToEdge);
    EXPECT_EQ(offsetU->wrapT, kGltfWrapClampToEdge);
    const GltfTextureRef& all = *s.materials[5].baseColor;
    ASSERT_TRUE(all.transform);
    EXPECT_DOUBLE_EQ(all.transform->offset[0], -0.2);
    EXPECT_DOUBLE_EQ(all.transform->offset[1], -0.1);
    EXPECT_DOUBLE_EQ(all.transform->rotation, 0.3);
    EXPECT_DOUBLE_EQ(all.transform->scale[0], 1.5);
    EXPECT_DOUBLE_EQ(all.transform->scale[1], 1.5);
    EXPECT_FALSE(all.transform->texCoord);
    EXPECT_EQ(s.materials[3].baseColor->transform->rotation, 0.39269908169872414);
    const GltfTextureRef& correct = *s.materials[6].baseColor;
    EXPECT_FALSE(correct.transform);
    EXPECT_EQ(correct.wrapS, kGltfWrapRepeat);  // no sampler
    // The extension's formula: rotation then offset.
    const auto uv = all.transform->apply({{1.0, 0.0}});
    EXPECT_NEAR(uv[0], 1.5 * std::cos(0.3) - 0.2, 1e-12);
    EXPECT_NEAR(uv[1], -1.5 * std::sin(0.3) - 0.1, 1e-12);
}

TEST(GltfRead, NormalTexturesAreRead) {
    ScratchDir dir;
    writeFile(dir.file("tri.bin"), floatBytes(kTriangle));
    std::string doc = minimalGltf("tri.bin");  // its primitive uses no material
    doc.pop_back();
    doc += R"(,"extensionsUsed":["KHR_texture_transform"],"materials":[)"
           R"({"normalTexture":{"index":0,"texCoord":1,"scale":0.25,"extensions":{"KHR_texture_transform":)"
           R"({"offset":[0.5,0],"rotation":0.3,"texCoord":2}}}},{"normalTexture":{"index":1}}],)"
           R"("samplers":[{"wrapS":33071}],"textures":[{"source":0,"sampler":0},{"source":0}],)"
           R"("images":[{"uri":"normal%20map.png"}]})";
    writeFile(dir.file("normal.gltf"), doc);
    Result<GltfScene> r = loadGltfScene(dir.file("normal.gltf"));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    ASSERT_EQ(r->materials.size(), 2u);
    const GltfMaterial& m = r->materials[0];
    ASSERT_TRUE(m.normal);
    EXPECT_EQ(m.map(GltfMapRole::Normal), &*m.normal);
    EXPECT_EQ(m.normal->texture, 0);
    EXPECT_EQ(fs::path(m.normal->imagePath).filename(), "normal map.png");
    EXPECT_EQ(m.normal->texCoord, 1);
    EXPECT_EQ(m.normal->uvSet(), 2);
    EXPECT_EQ(m.normal->wrapS, kGltfWrapClampToEdge);
    EXPECT_EQ(m.normal->wrapT, kGltfWrapRepeat);
    EXPECT_DOUBLE_EQ(m.normalScale, 0.25);
    ASSERT_TRUE(m.normal->transform);
    EXPECT_DOUBLE_EQ(m.normal->transform->offset[0], 0.5);
    EXPECT_DOUBLE_EQ(m.normal->transform->rotation, 0.3);
    EXPECT_EQ(m.map(GltfMapRole::BaseColor), nullptr);
    const GltfMaterial& plain = r->materials[1];
    ASSERT_TRUE(plain.normal);
    EXPECT_EQ(plain.normal->texture, 1);
    EXPECT_EQ(plain.normal->uvSet(), 0);
    EXPECT_DOUBLE_EQ(plain.normalScale, 1.0);  // the glTF default
    EXPECT_FALSE(plain.normal->transform);

    // A scale that is not a finite number is refused before parsing.
    for (const std::string& scale : {std::string(R"("much")"), std::string("1e999")}) {
        std::string bad = doc;
        bad.replace(bad.find(R"("scale":0.25)"), 12, R"("scale":)" + scale);
        const std::string path = dir.file("badscale.gltf");
        writeFile(path, bad);
        Result<GltfScene> b = loadGltfScene(path);
        expectOneLineError(b, Errc::InvalidData, path);
        EXPECT_NE(b.status().message().find(scale == "1e999" ? "1e999" : "materials[0].normalTexture.scale"),
                  std::string::npos)
            << b.status().message();
    }
}

TEST(GltfRead, SampleAssetRoundTrip) {
    Result<SampleAsset> asset = makeSampleAsset({64, 2});
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    ScratchDir dir;
    const std::string path = dir.file("sample asset.gltf");
    ASSERT_TRUE(writeGltf(asset->mesh, asset->baseColor, path).isOk());
    Result<GltfScene> r = loadGltfScene(path);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    ASSERT_EQ(r->primitives.size(), 1u);
    const GltfPrimitive& p = r->primitives[0];
    EXPECT_EQ(p.mesh.positions, asset->mesh.positions);
    EXPECT_EQ(p.mesh.triangles, asset->mesh.triangles);
    ASSERT_EQ(p.uvSets.size(), 1u);
    EXPECT_EQ(p.uvSets[0], asset->mesh.uvs);
    EXPECT_EQ(p.mesh.normals.size(), asset->mesh.normals.size());
    EXPECT_EQ(p.material, 0);
    ASSERT_TRUE(r->materials.at(0).baseColor);
    EXPECT_TRUE(fs::exists(r->materials[0].baseColor->imagePath)) << r->materials[0].baseColor->imagePath;
    EXPECT_EQ(r->skippedPrimitives, 0u);
}

TEST(GltfRead, GlbAndDataUriBuffers) {
    ScratchDir dir;
    // A data-URI buffer.
    const std::string b64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";  // kTriangle
    // Plus an embedded (data-URI) image on a material no primitive uses.
    std::string withImage = minimalGltf("data:application/octet-stream;base64," + b64);
    withImage.pop_back();
    withImage += R"(,"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
                 R"("textures":[{"source":0}],"images":[{"uri":"data:image/png;base64,iVBORw0KGgo="}]})";
    writeFile(dir.file("datauri.gltf"), withImage);
    Result<GltfScene> r = loadGltfScene(dir.file("datauri.gltf"));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 1u);
    EXPECT_EQ(r->primitives[0].mesh.positions[1][0], 1.0f);
    ASSERT_EQ(r->materials.size(), 1u);
    ASSERT_TRUE(r->materials[0].baseColor);
    EXPECT_TRUE(r->materials[0].baseColor->imagePath.empty());
    EXPECT_EQ(r->materials[0].baseColor->mimeType, "image/png");
    const std::vector<uint8_t> pngMagic{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_EQ(r->materials[0].baseColor->encodedBytes, pngMagic);

    // A .glb with the buffer in its BIN chunk.
    std::string json = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0,"scale":[2,2,2]}],)"
                       R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,)"
                       R"("componentType":5126,"count":3,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
                       R"("buffers":[{"byteLength":36}]})";
    while (json.size() % 4) json += ' ';
    const std::string bin = floatBytes(kTriangle);
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string glb = "glTF" + u32(2) + u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size())) +
                            u32(static_cast<uint32_t>(json.size())) + "JSON" + json +
                            u32(static_cast<uint32_t>(bin.size())) + std::string("BIN\0", 4) + bin;
    writeFile(dir.file("model.glb"), glb);
    r = loadGltfScene(dir.file("model.glb"));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    EXPECT_EQ(r->triangleCount(), 1u);
    EXPECT_EQ(r->primitives[0].mesh.positions[2][1], 2.0f);
    EXPECT_DOUBLE_EQ(r->bounds.max[0], 2.0);
}

TEST(GltfRead, StripsAndFansBecomeTriangleLists) {
    ScratchDir dir;
    writeFile(dir.file("strip.bin"), floatBytes({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}));
    writeFile(dir.file("fan.bin"), floatBytes({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
    for (int mode : {5, 6}) {
        const std::string path = dir.file("quad" + std::to_string(mode) + ".gltf");
        writeFile(path, minimalGltf(mode == 5 ? "strip.bin" : "fan.bin", 48, 4, mode));
        Result<GltfScene> r = loadGltfScene(path);
        ASSERT_TRUE(r.isOk()) << r.status().message();
        ASSERT_EQ(r->triangleCount(), 2u) << mode;
        for (const auto& t : r->primitives[0].mesh.triangles)
            EXPECT_GT(faceNormal(r->primitives[0].mesh, t)[2], 0.0) << "mode " << mode << " keeps CCW";
    }
}

TEST(GltfRead, BadInputIsRefusedWithOneLine) {
    ScratchDir dir;
    writeFile(dir.file("tri.bin"), floatBytes(kTriangle));
    const std::string good = dir.file("good.gltf");
    writeFile(good, minimalGltf("tri.bin"));
    ASSERT_TRUE(loadGltfScene(good).isOk());

    const std::string notJson = dir.file("notjson.gltf");
    writeFile(notJson, "this is { not json");
    expectOneLineError(loadGltfScene(notJson), Errc::InvalidData, notJson);

    writeFile(dir.file("short.bin"), floatBytes(kTriangle).substr(0, 20));
    const std::string truncated = dir.file("truncated.gltf");
    writeFile(truncated, minimalGltf("short.bin"));
    expectOneLineError(loadGltfScene(truncated), Errc::InvalidData, truncated);

    const std::string past = dir.file("past.gltf");
    writeFile(past, minimalGltf("tri.bin", 36, 4));  // 4 elements = 48 bytes in a 36-byte view
    expectOneLineError(loadGltfScene(past), Errc::InvalidData, past);
    EXPECT_NE(loadGltfScene(past).status().message().find("accessor 0"), std::string::npos)
        << loadGltfScene(past).status().message();

    std::vector<float> nan = kTriangle;
    nan[4] = std::numeric_limits<float>::quiet_NaN();
    writeFile(dir.file("nan.bin"), floatBytes(nan));
    const std::string nanPath = dir.file("nan.gltf");
    writeFile(nanPath, minimalGltf("nan.bin"));
    expectOneLineError(loadGltfScene(nanPath), Errc::InvalidData, nanPath);

    const std::string missingBin = dir.file("missingbin.gltf");
    writeFile(missingBin, minimalGltf("nothere.bin"));
    expectOneLineError(loadGltfScene(missingBin), Errc::InvalidData, missingBin);

    const std::string missing = dir.file("nothere.gltf");
    expectOneLineError(loadGltfScene(missing), Errc::Io, missing);

    const std::string points = dir.file("points.gltf");
    writeFile(points, minimalGltf("tri.bin", 36, 3, 0));
    Result<GltfScene> r = loadGltfScene(points);
    expectOneLineError(r, Errc::InvalidData, points);
    EXPECT_NE(r.status().message().find("no triangles"), std::string::npos) << r.status().message();

    // A material map whose TEXCOORD_1 the primitive lacks.
    std::string noUv = minimalGltf("tri.bin");
    noUv.replace(noUv.find(R"("mode":4)"), 8, R"("mode":4,"material":0)");
    noUv.pop_back();
    noUv += R"(,"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0,"texCoord":1}}}],)"
            R"("textures":[{"source":0}],"images":[{"uri":"missing.png"}]})";
    const std::string noUvPath = dir.file("nouv.gltf");
    writeFile(noUvPath, noUv);
    r = loadGltfScene(noUvPath);
    expectOneLineError(r, Errc::InvalidData, noUvPath);
    EXPECT_NE(r.status().message().find("TEXCOORD_1"), std::string::npos) << r.status().message();

    // The same for a normal map.
    std::string noNormalUv = minimalGltf("tri.bin");
    noNormalUv.replace(noNormalUv.find(R"("mode":4)"), 8, R"("mode":4,"material":0)");
    noNormalUv.pop_back();
    noNormalUv += R"(,"materials":[{"normalTexture":{"index":0}}],)"
                  R"("textures":[{"source":0}],"images":[{"uri":"missing.png"}]})";
    const std::string noNormalUvPath = dir.file("nonormaluv.gltf");
    writeFile(noNormalUvPath, noNormalUv);
    r = loadGltfScene(noNormalUvPath);
    expectOneLineError(r, Errc::InvalidData, noNormalUvPath);
    EXPECT_NE(r.status().message().find("normal map needs TEXCOORD_0"), std::string::npos) << r.status().message();
}

}  // namespace
