// oct2atlas's glTF output (formats/gltf/gltf_atlas_write.cpp): a generated
// model (two instances of a mesh, one mirrored, a morph target, a strip, a
// camera, an animation, a second map) and the real sample models, written
// with dummy atlases and read back; the real ones also through the Khronos
// glTF-Validator when OCTEX_GLTF_VALIDATOR names its npm package's folder.
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "octex/gltf_atlas.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;
using octex::test_support::ScratchDir;

template <typename T>
int addData(tinygltf::Model& m, const std::vector<T>& values, int componentType, int type, size_t count) {
    tinygltf::Buffer& b = m.buffers[0];
    while (b.data.size() % 4) b.data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = b.data.size();
    view.byteLength = values.size() * sizeof(T);
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    b.data.insert(b.data.end(), bytes, bytes + view.byteLength);
    m.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m.bufferViews.size() - 1);
    a.componentType = componentType;
    a.type = type;
    a.count = count;
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
}

int addVec3(tinygltf::Model& m, const std::vector<float>& v, bool bounds) {
    const int a = addData(m, v, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, v.size() / 3);
    if (bounds) {
        auto& acc = m.accessors[static_cast<size_t>(a)];
        acc.minValues = {1e9, 1e9, 1e9};
        acc.maxValues = {-1e9, -1e9, -1e9};
        for (size_t i = 0; i < v.size(); ++i) {
            acc.minValues[i % 3] = std::min(acc.minValues[i % 3], double(v[i]));
            acc.maxValues[i % 3] = std::max(acc.maxValues[i % 3], double(v[i]));
        }
    }
    return a;
}

std::vector<uint8_t> onePixelPng(uint8_t r, uint8_t g, uint8_t b) {
    Image image(1, 1, 3);
    image.pixels = {r, g, b};
    Result<std::vector<uint8_t>> png = encodeImage(image, "x.png");
    EXPECT_TRUE(png.isOk()) << png.status().message();
    return png.isOk() ? png.value() : std::vector<uint8_t>();
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
}

/// The generated model: mesh 0 (an indexed quad with NORMAL, TEXCOORD_0 and a
/// morph target; base colour map with KHR_texture_transform, normal map)
/// shown by node 0 and by node 1 mirrored (scale -1 in x); mesh 1 (a
/// triangle strip, no material) on node 2; a camera on node 3; an animation
/// of node 0's translation.
std::string writeGeneratedModel(const ScratchDir& dir) {
    tinygltf::Model m;
    m.asset.version = "2.0";
    m.buffers.resize(1);
    m.buffers[0].uri = "generated.bin";
    const std::vector<float> quad{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> normals{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> uvs{0, 1, 1, 1, 1, 0, 0, 0};
    const std::vector<float> morph{0, 0, 0.5f, 0, 0, 0.25f, 0, 0, 0, 0, 0, 0};
    const std::vector<uint16_t> quadIndices{0, 1, 2, 0, 2, 3};
    tinygltf::Primitive p;
    p.attributes["POSITION"] = addVec3(m, quad, true);
    p.attributes["NORMAL"] = addVec3(m, normals, false);
    p.attributes["TEXCOORD_0"] = addData(m, uvs, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 4);
    p.targets.push_back({{"POSITION", addVec3(m, morph, true)}});
    p.indices = addData(m, quadIndices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 6);
    p.material = 0;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh quadMesh;
    quadMesh.primitives.push_back(p);
    quadMesh.weights = {0.0};
    m.meshes.push_back(quadMesh);

    const std::vector<float> strip{0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1, 0, 2, 1};
    tinygltf::Primitive s;
    s.attributes["POSITION"] = addVec3(m, strip, true);
    s.mode = TINYGLTF_MODE_TRIANGLE_STRIP;
    tinygltf::Mesh stripMesh;
    stripMesh.primitives.push_back(s);
    m.meshes.push_back(stripMesh);

    tinygltf::Node n0, n1, n2, n3;
    n0.mesh = 0;
    n0.translation = {0, 0, 2};
    n1.mesh = 0;
    n1.scale = {-1, 1, 1};
    n2.mesh = 1;
    n3.camera = 0;
    n3.translation = {0, 0, 5};
    m.nodes = {n0, n1, n2, n3};
    tinygltf::Scene scene;
    scene.nodes = {0, 1, 2, 3};
    m.scenes.push_back(scene);
    m.defaultScene = 0;

    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.perspective.yfov = 0.8;
    cam.perspective.znear = 0.1;
    m.cameras.push_back(cam);

    const std::vector<float> times{0, 1}, moves{0, 0, 2, 0, 1, 2};
    tinygltf::AnimationSampler sampler;
    sampler.input = addData(m, times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 2);
    m.accessors.back().minValues = {0};
    m.accessors.back().maxValues = {1};
    sampler.output = addVec3(m, moves, false);
    sampler.interpolation = "LINEAR";
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "translation";
    tinygltf::Animation animation;
    animation.samplers.push_back(sampler);
    animation.channels.push_back(channel);
    m.animations.push_back(animation);

    writeBytes(dir.file("base.png"), onePixelPng(200, 100, 50));
    writeBytes(dir.file("normal.png"), onePixelPng(128, 128, 255));
    for (const char* name : {"base.png", "normal.png"}) {
        tinygltf::Image image;
        image.uri = name;
        m.images.push_back(image);
        tinygltf::Texture texture;
        texture.source = static_cast<int>(m.images.size() - 1);
        m.textures.push_back(texture);
    }
    tinygltf::Material material;
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.baseColorFactor = {0.5, 0.5, 0.5, 1.0};
    tinygltf::Value::Object transform;
    transform["offset"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(0.5), tinygltf::Value(0.0)});
    material.pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] = tinygltf::Value(transform);
    material.normalTexture.index = 1;
    material.normalTexture.scale = 0.5;
    m.materials.push_back(material);
    m.extensionsUsed.push_back("KHR_texture_transform");

    const std::string path = dir.file("generated.gltf");
    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(nullptr, nullptr);
    EXPECT_TRUE(writer.WriteGltfSceneToFile(&m, path, false, false, true, false));
    return path;
}

/// A dummy atlas: every triangle's corners made vertices of their own, UVs
/// distinct per corner, triangle t reading map t % mapCount.
std::vector<AtlasPrimitiveUvs> splitAtlas(const GltfScene& scene, uint32_t mapCount) {
    std::vector<AtlasPrimitiveUvs> out;
    for (const GltfPrimitive& p : scene.primitives) {
        AtlasPrimitiveUvs a;
        const size_t n = p.mesh.triangles.size();
        for (size_t t = 0; t < n; ++t) {
            std::array<uint32_t, 3> corners;
            for (size_t c = 0; c < 3; ++c) {
                corners[c] = static_cast<uint32_t>(a.sourceVertex.size());
                a.sourceVertex.push_back(p.mesh.triangles[t][c]);
                a.uvs.push_back({{float((double(t) + 0.25 * double(c) + 0.1) / double(n)), float(0.2 + 0.3 * c)}});
            }
            a.triangles.push_back(corners);
            a.triangleMap.push_back(static_cast<uint32_t>(t % mapCount));
        }
        out.push_back(std::move(a));
    }
    return out;
}

std::vector<AtlasMapFile> dummyMaps(size_t count) {
    std::vector<AtlasMapFile> maps;
    for (size_t j = 0; j < count; ++j) maps.push_back({onePixelPng(uint8_t(40 * j), 90, 160), "image/png"});
    return maps;
}

tinygltf::Model loadTiny(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    const bool glb =
        path.size() > 4 && (path.substr(path.size() - 4) == ".glb" || path.substr(path.size() - 4) == ".GLB");
    const bool ok =
        glb ? loader.LoadBinaryFromFile(&m, &err, &warn, path) : loader.LoadASCIIFromFile(&m, &err, &warn, path);
    EXPECT_TRUE(ok) << err;
    return m;
}

/// Checks the written scene against the source and its atlas: the same
/// texture-space corners, in the same winding, each primitive split by map
/// in map order, TEXCOORD_k the atlas UVs, the role's map on the atlas.
void expectAtlasScene(const GltfScene& source, const std::vector<AtlasPrimitiveUvs>& atlas, const GltfScene& written,
                      GltfMapRole role, bool glb, const std::vector<AtlasMapFile>& maps) {
    size_t w = 0;
    for (size_t i = 0; i < source.primitives.size(); ++i) {
        const GltfPrimitive& p = source.primitives[i];
        const AtlasPrimitiveUvs& a = atlas[i];
        std::set<uint32_t> used(a.triangleMap.begin(), a.triangleMap.end());
        for (uint32_t map : used) {
            ASSERT_LT(w, written.primitives.size());
            const GltfPrimitive& q = written.primitives[w++];
            EXPECT_EQ(q.node, p.node);
            const size_t k = p.uvSets.size();
            ASSERT_EQ(q.uvSets.size(), k + 1);
            size_t qt = 0;
            for (size_t t = 0; t < a.triangles.size(); ++t) {
                if (a.triangleMap[t] != map) continue;
                ASSERT_LT(qt, q.mesh.triangles.size());
                for (size_t c = 0; c < 3; ++c) {
                    const uint32_t qv = q.mesh.triangles[qt][c];
                    EXPECT_EQ(q.mesh.positions[qv], p.mesh.positions[p.mesh.triangles[t][c]]) << "triangle " << t;
                    EXPECT_EQ(q.uvSets[k][qv], a.uvs[a.triangles[t][c]]) << "triangle " << t;
                    for (size_t s = 0; s < k; ++s) EXPECT_EQ(q.uvSets[s][qv], p.uvSets[s][p.mesh.triangles[t][c]]);
                }
                ++qt;
            }
            EXPECT_EQ(qt, q.mesh.triangles.size());
            ASSERT_GE(q.material, 0);
            const GltfTextureRef* ref = written.materials[size_t(q.material)].map(role);
            ASSERT_NE(ref, nullptr);
            EXPECT_EQ(ref->texCoord, int(k));
            EXPECT_FALSE(ref->transform.has_value());
            EXPECT_EQ(ref->wrapS, kGltfWrapClampToEdge);
            if (glb) {
                EXPECT_EQ(ref->encodedBytes, maps[map].bytes);
            } else {
                const fs::path file(ref->imagePath);
                EXPECT_EQ(file.filename().string(),
                          fs::path(written.path).stem().string() + "_atlas" + std::to_string(map) + ".png");
            }
        }
    }
    EXPECT_EQ(w, written.primitives.size());
}

class GltfAtlasGenerated : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfAtlasGenerated, WritesTheAtlasAndKeepsTheRest) {
    ScratchDir dir("gltf_atlas");
    const std::string sourcePath = writeGeneratedModel(dir);
    Result<GltfScene> source = loadGltfScene(sourcePath);
    ASSERT_TRUE(source.isOk()) << source.status().message();
    ASSERT_EQ(source.value().primitives.size(), 3u);  // two quad instances, the strip
    const std::vector<AtlasPrimitiveUvs> atlas = splitAtlas(source.value(), 2);
    const std::vector<AtlasMapFile> maps = dummyMaps(2);
    fs::create_directory(dir.file("out"));
    const std::string outPath = dir.file(std::string("out/atlas") + GetParam());
    const bool glb = std::string(GetParam()) == ".GLB";
    const Status written = writeAtlasGltf(source.value(), atlas, maps, GltfMapRole::BaseColor, outPath);
    ASSERT_TRUE(written) << written.message();

    Result<GltfScene> back = loadGltfScene(outPath);
    ASSERT_TRUE(back.isOk()) << back.status().message();
    expectAtlasScene(source.value(), atlas, back.value(), GltfMapRole::BaseColor, glb, maps);

    // The factor set to 1; the normal map untouched, its file embedded.
    const GltfMaterial& mat = back.value().materials[size_t(back.value().primitives[0].material)];
    EXPECT_EQ(mat.baseColorFactor, (std::array<double, 4>{{1.0, 1.0, 1.0, 1.0}}));
    ASSERT_NE(mat.map(GltfMapRole::Normal), nullptr);
    EXPECT_EQ(mat.map(GltfMapRole::Normal)->texCoord, 0);
    EXPECT_EQ(mat.map(GltfMapRole::Normal)->encodedBytes, onePixelPng(128, 128, 255));  // embedded
    EXPECT_EQ(mat.normalScale, 0.5);
    // The strip had no material: the default made explicit.
    EXPECT_GE(back.value().primitives.back().material, 0);

    const tinygltf::Model src = loadTiny(sourcePath);
    const tinygltf::Model out = loadTiny(outPath);
    EXPECT_EQ(out.nodes.size(), src.nodes.size());
    EXPECT_EQ(out.cameras.size(), src.cameras.size());
    EXPECT_EQ(out.animations.size(), src.animations.size());
    EXPECT_EQ(out.skins.size(), src.skins.size());
    EXPECT_EQ(out.meshes.size(), src.meshes.size() + 1);  // the mirrored instance's copy
    EXPECT_NE(out.nodes[0].mesh, out.nodes[1].mesh);
    EXPECT_EQ(out.buffers.size(), 1u);
    // Nothing left unreferenced: the rebuilt primitives' old vertex data is dropped.
    std::set<int> accessors, views;
    for (const tinygltf::Mesh& mesh : out.meshes)
        for (const tinygltf::Primitive& p : mesh.primitives) {
            accessors.insert(p.indices);
            for (const auto& [semantic, a] : p.attributes) accessors.insert(a);
            for (const auto& target : p.targets)
                for (const auto& [semantic, a] : target) accessors.insert(a);
        }
    for (const tinygltf::Skin& skin : out.skins) accessors.insert(skin.inverseBindMatrices);
    for (const tinygltf::Animation& animation : out.animations)
        for (const tinygltf::AnimationSampler& sampler : animation.samplers)
            accessors.insert({sampler.input, sampler.output});
    accessors.erase(-1);
    EXPECT_EQ(accessors.size(), out.accessors.size());
    for (const tinygltf::Accessor& a : out.accessors) views.insert(a.bufferView);
    for (const tinygltf::Image& image : out.images) views.insert(image.bufferView);
    views.erase(-1);
    EXPECT_EQ(views.size(), out.bufferViews.size());
    for (int node : {0, 1}) {
        const tinygltf::Mesh& mesh = out.meshes[size_t(out.nodes[size_t(node)].mesh)];
        ASSERT_EQ(mesh.primitives.size(), 2u);  // split by map
        for (const tinygltf::Primitive& p : mesh.primitives) {
            ASSERT_EQ(p.targets.size(), 1u);
            const tinygltf::Accessor& target = out.accessors[size_t(p.targets[0].at("POSITION"))];
            EXPECT_EQ(target.count, out.accessors[size_t(p.attributes.at("POSITION"))].count);
            EXPECT_EQ(target.maxValues.size(), 3u);
            EXPECT_TRUE(p.attributes.count("NORMAL"));
        }
        EXPECT_EQ(mesh.weights, std::vector<double>{0.0});
    }
    std::set<std::string> expected{glb ? "atlas.GLB" : "atlas.gltf"};
    if (!glb) expected.insert({"atlas.bin", "atlas_atlas0.png", "atlas_atlas1.png"});
    std::set<std::string> entries;
    for (const auto& e : fs::directory_iterator(dir.file("out"))) entries.insert(e.path().filename().string());
    EXPECT_EQ(entries, expected);
}

INSTANTIATE_TEST_SUITE_P(GltfAtlas, GltfAtlasGenerated, ::testing::Values(".gltf", ".GLB"));

TEST(GltfAtlas, BadArgumentsAreRefusedAndWriteNothing) {
    ScratchDir dir("gltf_atlas_bad");
    Result<GltfScene> source = loadGltfScene(writeGeneratedModel(dir));
    ASSERT_TRUE(source.isOk()) << source.status().message();
    const GltfScene& scene = source.value();
    const std::vector<AtlasMapFile> maps = dummyMaps(2);
    const std::set<std::string> before = dir.entries();
    const std::string outPath = dir.file("out.gltf");
    auto expectRefused = [&](std::vector<AtlasPrimitiveUvs> atlas, const std::string& path, Errc code,
                             const std::string& part) {
        const Status s = writeAtlasGltf(scene, atlas, maps, GltfMapRole::BaseColor, path);
        ASSERT_FALSE(s);
        EXPECT_EQ(s.code(), code) << s.message();
        EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
        EXPECT_EQ(s.message().find('\n'), std::string::npos);
        EXPECT_EQ(dir.entries(), before);
    };
    const std::vector<AtlasPrimitiveUvs> good = splitAtlas(scene, 2);
    expectRefused({good[0]}, outPath, Errc::InvalidArgument, "atlas primitives");
    auto bad = good;
    bad[1].sourceVertex[2] = 99;
    expectRefused(bad, outPath, Errc::InvalidArgument, "past the primitive's");
    bad = good;
    bad[0].triangles[1][0] = 1000;
    expectRefused(bad, outPath, Errc::InvalidArgument, "past the");
    bad = good;
    bad[0].triangleMap[0] = 2;
    expectRefused(bad, outPath, Errc::InvalidArgument, "atlas map 2");
    bad = good;
    bad[2].triangles.pop_back();
    bad[2].triangleMap.pop_back();
    expectRefused(bad, outPath, Errc::InvalidArgument, "triangles");
    bad = good;
    std::swap(bad[0].triangles[0][1], bad[0].triangles[0][2]);
    expectRefused(bad, outPath, Errc::InvalidArgument, "corner 1 of triangle 0");
    bad = good;
    bad[0].uvs[0][0] = std::nanf("");
    expectRefused(bad, outPath, Errc::InvalidArgument, "not finite");
    {
        std::vector<AtlasMapFile> exr = maps;
        exr[1].mimeType = "image/x-exr";
        const Status s = writeAtlasGltf(scene, good, exr, GltfMapRole::BaseColor, dir.file("out.glb"));
        EXPECT_EQ(s.code(), Errc::InvalidArgument) << s.message();
        EXPECT_NE(s.message().find("EXR"), std::string::npos) << s.message();
        EXPECT_EQ(dir.entries(), before);
    }
    expectRefused(good, "", Errc::InvalidArgument, "path");
    expectRefused(good, dir.path, Errc::InvalidArgument, "directory");
    expectRefused(good, dir.file("missing/out.glb"), Errc::Io, "missing/out.glb");
    if (::geteuid() != 0) {
        fs::create_directory(dir.file("locked"));
        fs::permissions(dir.file("locked"), fs::perms::owner_read | fs::perms::owner_exec);
        const Status s = writeAtlasGltf(scene, good, maps, GltfMapRole::BaseColor, dir.file("locked/out.gltf"));
        EXPECT_EQ(s.code(), Errc::Io) << s.message();
        EXPECT_TRUE(fs::is_empty(dir.file("locked")));
        fs::permissions(dir.file("locked"), fs::perms::owner_all);
    }
}

TEST(GltfAtlas, AChangedSourceIsRefused) {
    ScratchDir dir("gltf_atlas_changed");
    const std::string path = writeGeneratedModel(dir);
    Result<GltfScene> source = loadGltfScene(path);
    ASSERT_TRUE(source.isOk()) << source.status().message();
    GltfScene scene = source.value();
    std::swap(scene.primitives[0].mesh.triangles[0][0], scene.primitives[0].mesh.triangles[0][1]);
    const Status s =
        writeAtlasGltf(scene, splitAtlas(scene, 1), dummyMaps(1), GltfMapRole::BaseColor, dir.file("out.gltf"));
    EXPECT_EQ(s.code(), Errc::InvalidData) << s.message();
    EXPECT_FALSE(fs::exists(dir.file("out.gltf")));
}

// ---- Real models, and the Khronos validator. ----

std::string assetPath(const std::string& name) {
    return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name + "/" + name + ".gltf";
}

/// The first role any material of the scene has a map for.
std::optional<GltfMapRole> firstRole(const GltfScene& scene) {
    for (GltfMapRole role : {GltfMapRole::BaseColor, GltfMapRole::Emissive, GltfMapRole::MetallicRoughness,
                             GltfMapRole::Occlusion, GltfMapRole::Normal})
        for (const GltfMaterial& m : scene.materials)
            if (m.map(role)) return role;
    return std::nullopt;
}

/// The validator's summary line and exit status for `path`, or nothing when
/// OCTEX_GLTF_VALIDATOR or node is missing.
std::optional<std::pair<int, std::string>> validate(const std::string& path) {
    const char* package = std::getenv("OCTEX_GLTF_VALIDATOR");
    if (!package || !*package || std::system("node --version >/dev/null 2>&1") != 0) return std::nullopt;
    const std::string command = "node '" + std::string(OCTEX_SOURCE_DIR) + "/tests/tools/gltf_validate.mjs' '" + path +
                                "' --validator '" + package + "' --verbose 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return std::nullopt;
    std::string output;
    char chunk[4096];
    while (size_t n = std::fread(chunk, 1, sizeof chunk, pipe)) output.append(chunk, n);
    const int status = ::pclose(pipe);
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, output);
}

class GltfAtlasAssets : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfAtlasAssets, OutputsLoadAndPassTheValidator) {
    const std::string name = GetParam();
    if (!fs::exists(assetPath(name))) GTEST_SKIP() << "no " << assetPath(name);
    Result<GltfScene> source = loadGltfScene(assetPath(name));
    ASSERT_TRUE(source.isOk()) << source.status().message();
    const std::optional<GltfMapRole> role = firstRole(source.value());
    ASSERT_TRUE(role.has_value());
    const std::vector<AtlasPrimitiveUvs> atlas = splitAtlas(source.value(), 2);
    const std::vector<AtlasMapFile> maps = dummyMaps(2);
    ScratchDir dir("gltf_atlas_" + name);
    bool validated = false;
    for (const char* ext : {".gltf", ".glb"}) {
        const std::string outPath = dir.file(name + "_atlas" + ext);
        const Status written = writeAtlasGltf(source.value(), atlas, maps, *role, outPath);
        ASSERT_TRUE(written) << written.message();
        Result<GltfScene> back = loadGltfScene(outPath);
        ASSERT_TRUE(back.isOk()) << back.status().message();
        expectAtlasScene(source.value(), atlas, back.value(), *role, std::string(ext) == ".glb", maps);
        if (const auto result = validate(outPath)) {
            validated = true;
            EXPECT_EQ(result->first, 0) << result->second;
            std::printf("%s%s: %s", name.c_str(), ext, result->second.substr(result->second.rfind("errors:")).c_str());
        }
    }
    if (!validated)
        GTEST_SKIP() << "loaded back; not validated: set OCTEX_GLTF_VALIDATOR to the gltf-validator package's folder";
}

INSTANTIATE_TEST_SUITE_P(GltfAtlas, GltfAtlasAssets,
                         ::testing::Values("BoxTextured", "Avocado", "FlightHelmet", "WaterBottle", "CesiumMan",
                                           "TwoSidedPlane", "SheenCloth", "TextureTransformTest", "MultiUVTest",
                                           "TextureCoordinateTest", "NegativeScaleTest"));

}  // namespace
