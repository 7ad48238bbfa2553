// The glTF and image readers against hostile input (issue 9): the checks made
// before tinygltf parses (formats/gltf/gltf_validate.h), counts checked before
// allocating, paths confined to the model's folder, the files a load reads,
// non-regular files, truncated JPEG and PNG maps, embedded maps.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/gltf_write.h"
#include "octex/image_io.h"
#include "octex/image_probe.h"
#include "octex/sample_asset.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;
using octex::test_support::ScratchDir;

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<uint8_t> bytesOf(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

/// One triangle (36 bytes of float VEC3 positions) in the buffer at `uri`;
/// `extra` is spliced into the root object (",\"name\":value..."), `accessor`
/// into the accessor.
std::string triangleGltf(const std::string& uri, const std::string& extra = "",
                         const std::string& accessor = R"("bufferView":0,"count":3)") {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
           R"("accessors":[{"componentType":5126,"type":"VEC3",)" +
           accessor + R"(}],"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"uri":")" + uri +
           R"(","byteLength":36}])" + extra + "}";
}

const std::string kTriangleBytes = [] {
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    return std::string(reinterpret_cast<const char*>(v), sizeof v);
}();

/// The error of loading `json` written as `name` in `dir`, beside tri.bin.
Status loadError(const ScratchDir& dir, const std::string& name, const std::string& json,
                 const GltfLoadOptions& options = {}) {
    writeFile(dir.file("tri.bin"), kTriangleBytes);
    writeFile(dir.file(name), json);
    Result<GltfScene> r = loadGltfScene(dir.file(name), options);
    return r.isOk() ? Status::ok() : r.status();
}

void expectRefused(const Status& s, const std::string& path, const std::string& part) {
    ASSERT_FALSE(s.isOk()) << "accepted: " << part;
    EXPECT_EQ(s.code(), Errc::InvalidData) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
    EXPECT_EQ(s.message().rfind(path + ": ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
}

TEST(GltfHostile, NestingIsCappedAt256LevelsOutsideStrings) {
    ScratchDir dir;
    auto nested = [](int levels) { return std::string(size_t(levels), '[') + std::string(size_t(levels), ']'); };
    // The root object is level 1, "extras" adds its levels.
    EXPECT_TRUE(loadError(dir, "255.gltf", triangleGltf("tri.bin", ",\"extras\":" + nested(255))).isOk());
    expectRefused(loadError(dir, "256.gltf", triangleGltf("tri.bin", ",\"extras\":" + nested(256))),
                  dir.file("256.gltf"), "deeper than 256 levels");
    expectRefused(loadError(dir, "deep.gltf", triangleGltf("tri.bin", ",\"extras\":" + nested(20000))),
                  dir.file("deep.gltf"), "deeper than 256 levels");
    // Brackets and escaped quotes inside strings are not nesting.
    const std::string text = ",\"extras\":\"\\\"" + std::string(5000, '[') + "\\\\\"";
    EXPECT_TRUE(loadError(dir, "string.gltf", triangleGltf("tri.bin", text)).isOk());
}

TEST(GltfHostile, FieldsTinyGltfReadsSilentlyAreRefused) {
    ScratchDir dir;
    ASSERT_TRUE(loadError(dir, "good.gltf", triangleGltf("tri.bin")).isOk());
    struct Case {
        std::string json;
        std::string field;
    };
    const std::string good = triangleGltf("tri.bin");
    auto with = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        const size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    const std::vector<Case> cases = {
        {with(R"("version":"2.0")", R"("version":"3.0")"), "asset.version: \"3.0\""},
        {with(R"("version":"2.0")", R"("version":2.0)"), "asset.version: 2.0"},
        {with(R"("version":"2.0")", R"("version":"2.0","minVersion":"2.1")"), "asset.minVersion: \"2.1\""},
        {triangleGltf("tri.bin", R"(,"extensionsRequired":["KHR_draco_mesh_compression"])"),
         "extensionsRequired[0]: \"KHR_draco_mesh_compression\" is not implemented"},
        {triangleGltf("tri.bin", R"(,"extensionsRequired":["KHR_texture_transform","EXT_meshopt_compression"])"),
         "extensionsRequired[1]"},
        {triangleGltf("tri.bin", "", R"("bufferView":0,"count":3,"byteOffset":-4)"), "accessors[0].byteOffset: -4"},
        {triangleGltf("tri.bin", "", R"("bufferView":-1,"count":3)"), "accessors[0].bufferView: -1"},
        {triangleGltf("tri.bin", "", R"("bufferView":0,"count":"3")"), "accessors[0].count: \"3\""},
        {triangleGltf("tri.bin", "", R"("bufferView":0,"count":3.5)"), "accessors[0].count: 3.5"},
        {with(R"("byteLength":36}],"buffers")", R"("byteLength":36,"byteStride":-12}],"buffers")"),
         "bufferViews[0].byteStride: -12"},
        {with(R"("byteLength":36}],"buffers")", R"("byteLength":36,"byteOffset":-1}],"buffers")"),
         "bufferViews[0].byteOffset: -1"},
        {with(R"("POSITION":0})", R"("POSITION":0},"material":-1)"), "meshes[0].primitives[0].material: -1"},
        {with(R"("POSITION":0})", R"("POSITION":0},"indices":-3)"), "meshes[0].primitives[0].indices: -3"},
        {with(R"("POSITION":0})", R"("POSITION":0},"mode":7)"), "meshes[0].primitives[0].mode: 7"},
        {with(R"("componentType":5126)", R"("componentType":5130)"), "accessors[0].componentType: 5130"},
        {with(R"("type":"VEC3")", R"("type":"VEC5")"), "accessors[0].type: \"VEC5\""},
        {with(R"({"mesh":0})", R"({"mesh":0,"matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0]})"),
         "nodes[0].matrix: [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0] is not an array of 16 numbers"},
        {with(R"({"mesh":0})", R"({"mesh":0,"matrix":"identity"})"), "nodes[0].matrix: \"identity\""},
        {with(R"({"mesh":0})", R"({"mesh":0,"translation":[0,"1",0]})"), "nodes[0].translation"},
        {with(R"({"mesh":0})", R"({"mesh":0,"rotation":[0,0,0]})"), "nodes[0].rotation"},
        {with(R"({"mesh":0})", R"({"mesh":0,"scale":[1,1]})"), "nodes[0].scale"},
        {with(R"({"mesh":0})", R"({"mesh":-1})"), "nodes[0].mesh: -1"},
        {with(R"("scene":0)", R"("scene":-1)"), "scene: -1"},
        {triangleGltf("tri.bin", R"(,"samplers":[{"wrapS":12345}])"), "samplers[0].wrapS: 12345"},
        {triangleGltf("tri.bin", R"(,"samplers":[{"wrapT":"REPEAT"}])"), "samplers[0].wrapT: \"REPEAT\""},
        {triangleGltf("tri.bin", R"(,"samplers":[{"magFilter":9984}])"), "samplers[0].magFilter: 9984"},
        {triangleGltf("tri.bin", R"(,"materials":[{"pbrMetallicRoughness":{"baseColorFactor":"red"}}])"),
         "materials[0].pbrMetallicRoughness.baseColorFactor: \"red\""},
        {triangleGltf("tri.bin", R"(,"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1]}}])"),
         "is not an array of 4 numbers"},
        {triangleGltf("tri.bin", R"(,"materials":[{"emissiveFactor":[1,"1",1]}])"), "materials[0].emissiveFactor"},
        {triangleGltf("tri.bin", R"(,"materials":[{"pbrMetallicRoughness":{"roughnessFactor":"0.5"}}])"),
         "roughnessFactor: \"0.5\" is not a number"},
        {triangleGltf("tri.bin", R"(,"materials":[{"emissiveTexture":{"index":0,"extensions":)"
                                 R"({"KHR_texture_transform":{"scale":"2"}}}}])"),
         "materials[0].emissiveTexture.extensions.KHR_texture_transform.scale"},
        {triangleGltf("tri.bin", R"(,"textures":[{"source":-1}])"), "textures[0].source: -1"},
        {triangleGltf("tri.bin", R"(,"skins":[{"joints":[0,-1]}])"), "skins[0].joints[1]: -1"},
        {triangleGltf("tri.bin", R"(,"cameras":[{"type":"perspective","perspective":{"yfov":"wide"}}])"),
         "cameras[0].perspective.yfov"},
    };
    for (size_t i = 0; i < cases.size(); ++i) {
        const std::string name = "case" + std::to_string(i) + ".gltf";
        expectRefused(loadError(dir, name, cases[i].json), dir.file(name), cases[i].field);
    }
    // What the checks allow: another 2.x version, the two implemented extensions.
    EXPECT_TRUE(loadError(dir, "v21.gltf", with(R"("version":"2.0")", R"("version":"2.1")")).isOk());
    EXPECT_TRUE(loadError(dir, "ext.gltf",
                          triangleGltf("tri.bin", R"(,"extensionsRequired":)"
                                                  R"(["KHR_texture_transform","KHR_mesh_quantization"])"))
                    .isOk());
}

TEST(GltfHostile, GlbContainerVersionMustBe2) {
    ScratchDir dir;
    std::string json = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                       R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,)"
                       R"("componentType":5126,"count":3,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
                       R"("buffers":[{"byteLength":36}]})";
    while (json.size() % 4) json += ' ';
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    auto glb = [&](uint32_t version) {
        return "glTF" + u32(version) + u32(uint32_t(28 + json.size() + kTriangleBytes.size())) +
               u32(uint32_t(json.size())) + "JSON" + json + u32(uint32_t(kTriangleBytes.size())) +
               std::string("BIN\0", 4) + kTriangleBytes;
    };
    writeFile(dir.file("v2.glb"), glb(2));
    EXPECT_TRUE(loadGltfScene(dir.file("v2.glb")).isOk());
    writeFile(dir.file("v3.glb"), glb(3));
    expectRefused(loadGltfScene(dir.file("v3.glb")).status(), dir.file("v3.glb"), "GLB: container version 3 is not 2");
    writeFile(dir.file("cut.glb"), glb(2).substr(0, 60));
    expectRefused(loadGltfScene(dir.file("cut.glb")).status(), dir.file("cut.glb"), "GLB: ");
}

TEST(GltfHostile, CountsAreCheckedAgainstTheirBytesBeforeAllocating) {
    ScratchDir dir;
    // Without a buffer view: at most as many elements as the buffers have bytes
    // (3 VEC3 floats = 36 bytes fit the 36-byte buffer; 4 do not).
    EXPECT_TRUE(loadError(dir, "zeros.gltf", triangleGltf("tri.bin", "", R"("count":3)")).isOk());
    expectRefused(loadError(dir, "four.gltf", triangleGltf("tri.bin", "", R"("count":4)")), dir.file("four.gltf"),
                  "accessor 0: 4 elements without a buffer view exceed the 36 bytes of the file's buffers");
    // 2^32 elements (48 GiB as doubles) answer at once, in a 36-byte view or without one.
    expectRefused(loadError(dir, "huge.gltf", triangleGltf("tri.bin", "", R"("bufferView":0,"count":4294967296)")),
                  dir.file("huge.gltf"), "accessor 0: 4294967296 elements point outside buffer 0");
    expectRefused(loadError(dir, "hugenoview.gltf", triangleGltf("tri.bin", "", R"("count":200000000)")),
                  dir.file("hugenoview.gltf"), "200000000 elements without a buffer view");
}

TEST(GltfHostile, AttributeFormatsAreThoseGltfAllows) {
    ScratchDir dir;
    // 36 bytes read as 3 UNSIGNED_SHORT VEC3 (18 bytes) fit the view.
    const std::string ushort = R"("bufferView":0,"count":3,"componentType":5123)";
    std::string json = triangleGltf("tri.bin", "", ushort);
    json.replace(json.find(R"("componentType":5126,)"), 21, "");
    expectRefused(loadError(dir, "ushort.gltf", json), dir.file("ushort.gltf"),
                  "POSITION: accessor 0 is UNSIGNED_SHORT, not FLOAT (integer types need KHR_mesh_quantization");
    json.pop_back();
    json += R"(,"extensionsUsed":["KHR_mesh_quantization"],"extensionsRequired":["KHR_mesh_quantization"]})";
    EXPECT_TRUE(loadError(dir, "quantized.gltf", json).isOk()) << loadError(dir, "quantized.gltf", json).message();
}

TEST(GltfHostile, PathsOutsideTheFolderNeedTheOption) {
    ScratchDir dir;
    fs::create_directory(dir.file("model"));
    writeFile(dir.file("tri.bin"), kTriangleBytes);
    GltfLoadOptions allow;
    allow.allowOutsidePaths = true;
    for (const std::string& uri :
         std::vector<std::string>{"../tri.bin", "%2e%2e/tri.bin", "sub/%2E%2E/%2e%2e/tri.bin", dir.file("tri.bin")}) {
        const std::string path = dir.file("model/m.gltf");
        writeFile(path, triangleGltf(uri));
        Result<GltfScene> refused = loadGltfScene(path);
        expectRefused(refused.status(), path, "buffers[0].uri: ");
        EXPECT_NE(refused.status().message().find("names a file outside the model's folder"), std::string::npos);
        EXPECT_NE(refused.status().message().find("--allow-outside-paths"), std::string::npos);
        if (uri.rfind("sub/", 0) == 0) fs::create_directory(dir.file("model/sub"));
        Result<GltfScene> allowed = loadGltfScene(path, allow);
        ASSERT_TRUE(allowed.isOk()) << uri << ": " << allowed.status().message();
        EXPECT_EQ(allowed->triangleCount(), 1u);
    }
    // Inside the folder, also through "..": read.
    fs::create_directory(dir.file("model/sub"));
    writeFile(dir.file("model/tri.bin"), kTriangleBytes);
    writeFile(dir.file("model/in.gltf"), triangleGltf("sub/../tri.bin"));
    EXPECT_TRUE(loadGltfScene(dir.file("model/in.gltf")).isOk());
}

TEST(GltfHostile, BuffersAreNotLookedForInTheCurrentFolder) {
    // tinygltf also searches "." for a buffer: the unit tests run from the
    // project root, where CMakeLists.txt lies; a model elsewhere naming it
    // must not find it.
    ASSERT_TRUE(fs::exists("CMakeLists.txt"));
    ScratchDir dir;
    writeFile(dir.file("m.gltf"), triangleGltf("CMakeLists.txt"));
    expectRefused(loadGltfScene(dir.file("m.gltf")).status(), dir.file("m.gltf"), "File not found : CMakeLists.txt");
}

TEST(GltfHostile, NonRegularFilesAreRefused) {
    ScratchDir dir;
    ASSERT_EQ(::mkfifo(dir.file("fifo.bin").c_str(), 0600), 0);
    writeFile(dir.file("m.gltf"), triangleGltf("fifo.bin"));
    expectRefused(loadGltfScene(dir.file("m.gltf")).status(), dir.file("m.gltf"),
                  dir.file("fifo.bin") + ": is not a regular file");
    fs::create_symlink("/dev/zero", dir.file("zero.bin"));
    writeFile(dir.file("z.gltf"), triangleGltf("zero.bin"));
    expectRefused(loadGltfScene(dir.file("z.gltf")).status(), dir.file("z.gltf"), "zero.bin: is not a regular file");
    expectRefused(loadGltfScene("/dev/zero").status(), "/dev/zero", "is not a regular file");
    // Images opened by name: never handed to a decoder.
    for (const std::string& path : std::vector<std::string>{"/dev/zero", dir.file("fifo.bin")}) {
        EXPECT_EQ(readImage(path).status().code(), Errc::InvalidData) << path;
        EXPECT_EQ(readImageForDiff(path).status().code(), Errc::InvalidData) << path;
        EXPECT_EQ(readTextureMap(path, true).status().code(), Errc::InvalidData) << path;
        EXPECT_EQ(checkTextureMap(path).code(), Errc::InvalidData) << path;
        EXPECT_EQ(probeImage(path).status().code(), Errc::InvalidData) << path;
    }
    EXPECT_EQ(readImage(dir.path).status().code(), Errc::Io) << "a directory, as every tool reports it";
}

TEST(GltfHostile, SceneListsEveryFileItReadsOrNames) {
    Result<SampleAsset> asset = makeSampleAsset({64, 2});
    ASSERT_TRUE(asset.isOk());
    ScratchDir dir;
    const std::string path = dir.file("s.gltf");
    ASSERT_TRUE(writeGltf(asset->mesh, asset->baseColor, path).isOk());
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    ASSERT_EQ(scene->files.size(), 3u);
    EXPECT_EQ(scene->files[0], path);
    for (const std::string& f : scene->files) EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_TRUE(fs::equivalent(scene->files[2], scene->materials.at(0).baseColor->imagePath));
    // A data-URI buffer is no file; a map named but missing is listed.
    writeFile(dir.file("d.gltf"),
              triangleGltf("data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA",
                           R"(,"images":[{"uri":"missing%20map.png"}])"));
    scene = loadGltfScene(dir.file("d.gltf"));
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    EXPECT_EQ(scene->files, (std::vector<std::string>{dir.file("d.gltf"), dir.file("missing map.png")}));
}

/// The sample asset's map as PNG bytes, and a JPEG of it.
struct Maps {
    std::string png, jpeg;
};
Maps sampleMaps(const ScratchDir& dir) {
    Result<SampleAsset> asset = makeSampleAsset({64, 2});
    EXPECT_TRUE(asset.isOk());
    EXPECT_TRUE(writeImage(asset->baseColor, dir.file("m.png")).isOk());
    EXPECT_TRUE(writeImage(asset->baseColor, dir.file("m.jpg")).isOk());
    return {readFile(dir.file("m.png")), readFile(dir.file("m.jpg"))};
}

TEST(GltfHostile, EmbeddedMapsDecodeAsTheirFiles) {
    ScratchDir dir;
    const Maps maps = sampleMaps(dir);
    for (const auto& [file, bytes, mime] :
         {std::make_tuple("m.png", maps.png, "image/png"), std::make_tuple("m.jpg", maps.jpeg, "image/jpeg")}) {
        Result<DecodedMap> fromFile = readTextureMap(dir.file(file), true);
        ASSERT_TRUE(fromFile.isOk()) << fromFile.status().message();
        // Named without an extension, as uv2oct names an embedded map.
        Result<DecodedMap> embedded = readTextureMap(bytesOf(bytes), "image 0 (embedded)", true, mime);
        ASSERT_TRUE(embedded.isOk()) << embedded.status().message();
        EXPECT_EQ(embedded->map.texels, fromFile->map.texels) << file;
        EXPECT_TRUE(checkTextureMap(bytesOf(bytes), "image 0 (embedded)", mime).isOk());
    }
}

TEST(GltfHostile, TruncatedJpegAndPngMapsAreRefused) {
    ScratchDir dir;
    const Maps maps = sampleMaps(dir);
    const struct {
        std::string name, bytes, message;
    } cut[] = {
        {"half.jpg", maps.jpeg.substr(0, maps.jpeg.size() / 2),
         "truncated JPEG: the data ends before its end-of-image marker"},
        {"noeoi.jpg", maps.jpeg.substr(0, maps.jpeg.size() - 2), "truncated JPEG"},
        {"half.png", maps.png.substr(0, maps.png.size() / 2), "truncated or damaged PNG"},
        {"noiend.png", maps.png.substr(0, maps.png.size() - 12), "the data ends before the IEND chunk"},
    };
    for (const auto& c : cut) {
        writeFile(dir.file(c.name), c.bytes);
        for (const Status& s : {readTextureMap(dir.file(c.name), true).status(), checkTextureMap(dir.file(c.name)),
                                readImage(dir.file(c.name)).status(), readImageForDiff(dir.file(c.name)).status(),
                                readTextureMap(bytesOf(c.bytes), "embedded " + c.name, true).status()}) {
            EXPECT_EQ(s.code(), Errc::InvalidData) << c.name << ": " << s.message();
            EXPECT_NE(s.message().find(c.message), std::string::npos) << s.message();
            EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
        }
    }
    // A flipped byte inside the PNG's image data: that chunk's CRC fails.
    std::string flipped = maps.png;
    flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x55);
    writeFile(dir.file("flipped.png"), flipped);
    const Status s = checkTextureMap(dir.file("flipped.png"));
    EXPECT_NE(s.message().find("fails its CRC"), std::string::npos) << s.message();
    // Complete files with bytes after the end marker still decode (as their decoders allow).
    writeFile(dir.file("trailing.jpg"), maps.jpeg + std::string(16, '\0'));
    EXPECT_TRUE(checkTextureMap(dir.file("trailing.jpg")).isOk());
}

}  // namespace
