// The tinygltf writer adapter (DESIGN.md §10: tinygltf types stay in formats/gltf).
#include "octex/gltf_write.h"

#include <tiny_gltf.h>

#include <filesystem>
#include <vector>

#include "gltf_output_files.h"
#include "octex/image_io.h"
#include "octex/versions.h"

namespace octex {
namespace {

namespace fs = std::filesystem;
using namespace gltf_detail;

template <typename T>
size_t appendBytes(std::vector<unsigned char>& buffer, const std::vector<T>& items) {
    const size_t offset = buffer.size();
    const auto* bytes = reinterpret_cast<const unsigned char*>(items.data());
    buffer.insert(buffer.end(), bytes, bytes + items.size() * sizeof(T));
    while (buffer.size() % 4 != 0) buffer.push_back(0);  // keeps every view 4-byte aligned
    return offset;
}

/// Adds a buffer view over bytes [offset, offset + length) of buffer 0 and an
/// accessor over it; returns the accessor's index.
int addAccessor(tinygltf::Model& model, size_t offset, size_t length, int target, int componentType, int type,
                size_t count) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    view.target = target;
    model.bufferViews.push_back(view);

    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    accessor.byteOffset = 0;
    accessor.normalized = false;
    accessor.componentType = componentType;
    accessor.count = count;
    accessor.type = type;
    model.accessors.push_back(accessor);
    return static_cast<int>(model.accessors.size() - 1);
}

}  // namespace

Status checkGltfOutputPath(const std::string& gltfPath) {
    if (gltfPath.empty())
        return invalidArgument("a glTF output needs a file path (its .bin and PNG are written beside it)");
    const fs::path outPath(gltfPath);
    const std::string stem = outPath.stem().string();
    if (!outPath.has_filename() || stem.empty() || stem == "." || stem == "..")
        return invalidArgument(gltfPath + ": the glTF path has no file name");
    return Status::ok();
}

Status writeGltf(const TriangleMesh& mesh, const Image& baseColor, const std::string& gltfPath) {
    OCTEX_RETURN_IF_ERROR(checkGltfOutputPath(gltfPath));
    const fs::path outPath(gltfPath);
    const std::string stem = outPath.stem().string();
    OCTEX_RETURN_IF_ERROR(validateMesh(mesh).withContext(gltfPath));
    if (mesh.positions.empty() || mesh.triangles.empty())
        return invalidArgument(gltfPath + ": the mesh has no triangles");
    if (mesh.uvs.empty()) return invalidArgument(gltfPath + ": the mesh has no UVs for its base colour map");
    OCTEX_RETURN_IF_ERROR(validateImage(baseColor).withContext(gltfPath + ": base colour map"));

    const std::string dir = outPath.has_parent_path() ? outPath.parent_path().string() : std::string(".");
    const std::string binName = stem + ".bin";
    const std::string pngName = stem + "_baseColor.png";
    const std::string gltfName = outPath.filename().string();

    // ---- The model. ----
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = std::string("octex ") + octexVersion();

    tinygltf::Buffer buffer;
    buffer.uri = encodeUri(binName);
    const size_t n = mesh.positions.size();
    const size_t posOffset = appendBytes(buffer.data, mesh.positions);
    const size_t nrmOffset = mesh.normals.empty() ? 0 : appendBytes(buffer.data, mesh.normals);
    const size_t uvOffset = appendBytes(buffer.data, mesh.uvs);
    const size_t idxOffset = appendBytes(buffer.data, mesh.triangles);

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.material = 0;
    int position = addAccessor(model, posOffset, n * 12, TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_COMPONENT_TYPE_FLOAT,
                               TINYGLTF_TYPE_VEC3, n);
    const Aabb box = mesh.bounds();
    model.accessors[static_cast<size_t>(position)].minValues = {box.min[0], box.min[1], box.min[2]};
    model.accessors[static_cast<size_t>(position)].maxValues = {box.max[0], box.max[1], box.max[2]};
    primitive.attributes["POSITION"] = position;
    if (!mesh.normals.empty())
        primitive.attributes["NORMAL"] = addAccessor(model, nrmOffset, n * 12, TINYGLTF_TARGET_ARRAY_BUFFER,
                                                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    primitive.attributes["TEXCOORD_0"] = addAccessor(model, uvOffset, n * 8, TINYGLTF_TARGET_ARRAY_BUFFER,
                                                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
    primitive.indices =
        addAccessor(model, idxOffset, mesh.triangles.size() * 12, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.triangles.size() * 3);
    const size_t bufferBytes = buffer.data.size();
    model.buffers.push_back(std::move(buffer));

    tinygltf::Mesh gltfMesh;
    gltfMesh.name = stem;
    gltfMesh.primitives.push_back(primitive);
    model.meshes.push_back(gltfMesh);

    tinygltf::Node node;
    node.name = stem;
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    tinygltf::Image image;
    image.name = stem + "_baseColor";
    image.uri = encodeUri(pngName);  // no pixel data: the PNG is written by writeImage
    model.images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
    sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    model.samplers.push_back(sampler);
    tinygltf::Texture texture;
    texture.sampler = 0;
    texture.source = 0;
    model.textures.push_back(texture);

    tinygltf::Material material;
    material.name = stem;
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.baseColorTexture.texCoord = 0;
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 1.0;
    model.materials.push_back(material);

    // ---- The files: all in a temporary directory beside the output, then renamed. ----
    OCTEX_ASSIGN_OR_RETURN(const TempDir tempDir, TempDir::create(dir, gltfName, gltfPath));
    const std::string tempGltf = tempDir.file(gltfName);
    const std::string tempBin = tempDir.file(model.buffers[0].uri);  // tinygltf saves it under its URI
    const std::string tempPng = tempDir.file(pngName);

    OCTEX_RETURN_IF_ERROR(writeImage(baseColor, tempPng).withContext(gltfPath));

    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(nullptr, nullptr);  // keep the image's URI; no pixels to write
    if (!writer.WriteGltfSceneToFile(&model, tempGltf, /*embedImages=*/false, /*embedBuffers=*/false,
                                     /*prettyPrint=*/true, /*writeBinary=*/false))
        return ioError(gltfPath + ": cannot write the glTF files");
    // tinygltf does not report failed writes (a full disk): check what landed.
    OCTEX_ASSIGN_OR_RETURN(const uintmax_t binSize, writtenSize(tempBin, dir + "/" + binName));
    if (binSize != bufferBytes) return ioError(dir + "/" + binName + ": cannot write: the file is incomplete");
    OCTEX_ASSIGN_OR_RETURN(const uintmax_t gltfSize, writtenSize(tempGltf, gltfPath));
    if (gltfSize == 0) return ioError(gltfPath + ": cannot write: the file is incomplete");

    OCTEX_RETURN_IF_ERROR(moveInto(tempBin, dir + "/" + binName));
    OCTEX_RETURN_IF_ERROR(moveInto(tempPng, dir + "/" + pngName));
    OCTEX_RETURN_IF_ERROR(moveInto(tempGltf, gltfPath));
    return Status::ok();
}

}  // namespace octex
