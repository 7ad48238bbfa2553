// oct2atlas's glTF output (gltf_atlas.h): the source file read again, its
// scene primitives rebuilt over their atlas vertices, the atlas maps added,
// everything else carried over as tinygltf read it.
#include "octex/gltf_atlas.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "../image/regular_file.h"
#include "gltf_accessor.h"
#include "gltf_compact.h"
#include "gltf_file_access.h"
#include "gltf_model_load.h"
#include "gltf_output_files.h"
#include "gltf_scene_model.h"
#include "gltf_triangles.h"
#include "gltf_uri.h"
#include "octex/gltf_write.h"
#include "octex/versions.h"

namespace octex {
namespace {

namespace fs = std::filesystem;
using namespace gltf_detail;

constexpr const char* kTextureTransform = "KHR_texture_transform";

std::string lowercase(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

/// The file extension of an atlas map of that MIME type, or "" for one not written.
std::string mapExtension(const std::string& mimeType) {
    if (mimeType == "image/png") return "png";
    if (mimeType == "image/jpeg") return "jpg";
    if (mimeType == "image/x-exr") return "exr";
    return "";
}

std::string primitiveName(const GltfPrimitive& p, size_t index) {
    return "primitive " + std::to_string(index) + " (mesh " + std::to_string(p.meshIndex) + " primitive " +
           std::to_string(p.primitiveIndex) + ")";
}

Status checkPrimitive(const GltfPrimitive& p, const AtlasPrimitiveUvs& a, size_t mapCount, const std::string& what) {
    const size_t sourceCount = p.mesh.positions.size();
    const size_t vertexCount = a.sourceVertex.size();
    if (a.uvs.size() != vertexCount)
        return invalidArgument(what + ": " + std::to_string(a.uvs.size()) + " UVs for " + std::to_string(vertexCount) +
                               " vertices");
    for (size_t v = 0; v < vertexCount; ++v) {
        if (a.sourceVertex[v] >= sourceCount)
            return invalidArgument(what + ": vertex " + std::to_string(v) + " copies vertex " +
                                   std::to_string(a.sourceVertex[v]) + ", past the primitive's " +
                                   std::to_string(sourceCount));
        if (!std::isfinite(a.uvs[v][0]) || !std::isfinite(a.uvs[v][1]))
            return invalidArgument(what + ": the UV of vertex " + std::to_string(v) + " is not finite");
    }
    if (a.triangles.size() != p.mesh.triangles.size())
        return invalidArgument(what + ": " + std::to_string(a.triangles.size()) + " triangles for the primitive's " +
                               std::to_string(p.mesh.triangles.size()));
    if (a.triangleMap.size() != a.triangles.size())
        return invalidArgument(what + ": " + std::to_string(a.triangleMap.size()) + " triangle maps for " +
                               std::to_string(a.triangles.size()) + " triangles");
    for (size_t t = 0; t < a.triangles.size(); ++t) {
        for (size_t c = 0; c < 3; ++c) {
            const uint32_t v = a.triangles[t][c];
            if (v >= vertexCount)
                return invalidArgument(what + ": triangle " + std::to_string(t) + " names vertex " + std::to_string(v) +
                                       ", past the " + std::to_string(vertexCount) + " vertices");
            if (a.sourceVertex[v] != p.mesh.triangles[t][c])
                return invalidArgument(what + ": corner " + std::to_string(c) + " of triangle " + std::to_string(t) +
                                       " copies vertex " + std::to_string(a.sourceVertex[v]) + ", not the triangle's " +
                                       std::to_string(p.mesh.triangles[t][c]));
        }
        if (a.triangleMap[t] >= mapCount)
            return invalidArgument(what + ": triangle " + std::to_string(t) + " reads atlas map " +
                                   std::to_string(a.triangleMap[t]) + ", past the " + std::to_string(mapCount) +
                                   " maps");
    }
    return Status::ok();
}

Status checkArguments(const GltfScene& scene, const std::vector<AtlasPrimitiveUvs>& primitives,
                      const std::vector<AtlasMapFile>& maps, const std::string& outPath, bool glb) {
    OCTEX_RETURN_IF_ERROR(checkGltfOutputPath(outPath));
    std::error_code ec;
    if (fs::is_directory(outPath, ec)) return invalidArgument(outPath + ": is a directory, not a glTF file path");
    if (primitives.size() != scene.primitives.size())
        return invalidArgument(outPath + ": " + std::to_string(primitives.size()) + " atlas primitives for the " +
                               std::to_string(scene.primitives.size()) + " of the scene");
    for (size_t m = 0; m < maps.size(); ++m) {
        if (mapExtension(maps[m].mimeType).empty())
            return invalidArgument(outPath + ": atlas map " + std::to_string(m) + " has MIME type '" +
                                   maps[m].mimeType + "', not image/png, image/jpeg or image/x-exr");
        if (maps[m].bytes.empty()) return invalidArgument(outPath + ": atlas map " + std::to_string(m) + " is empty");
        if (glb && maps[m].mimeType == "image/x-exr")
            return invalidArgument(outPath + ": atlas map " + std::to_string(m) +
                                   " is an EXR, which a .glb cannot hold (glTF images are PNG or JPEG): "
                                   "write a .gltf, the EXR beside it");
    }
    for (size_t i = 0; i < primitives.size(); ++i)
        OCTEX_RETURN_IF_ERROR(checkPrimitive(scene.primitives[i], primitives[i], maps.size(),
                                             outPath + ": " + primitiveName(scene.primitives[i], i)));
    return Status::ok();
}

/// Per triangle of `p`: whether loadGltfScene reversed it from the file's
/// winding. InvalidData when the file no longer holds the primitive as loaded.
Result<std::vector<bool>> reversedTriangles(const tinygltf::Model& model, const GltfPrimitive& p,
                                            const std::string& what) {
    const Status changed = invalidData(what + ": the file no longer holds the primitive loaded from it");
    if (p.node < 0 || static_cast<size_t>(p.node) >= model.nodes.size() ||
        model.nodes[static_cast<size_t>(p.node)].mesh != p.meshIndex || p.meshIndex < 0 ||
        static_cast<size_t>(p.meshIndex) >= model.meshes.size())
        return changed;
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(p.meshIndex)];
    if (p.primitiveIndex < 0 || static_cast<size_t>(p.primitiveIndex) >= mesh.primitives.size()) return changed;
    const tinygltf::Primitive& prim = mesh.primitives[static_cast<size_t>(p.primitiveIndex)];
    auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end() || position->second < 0 ||
        static_cast<size_t>(position->second) >= model.accessors.size() ||
        model.accessors[static_cast<size_t>(position->second)].count != p.mesh.positions.size())
        return changed;
    OCTEX_ASSIGN_OR_RETURN(const TriangleList file, fileTriangles(model, prim, p.mesh.positions.size(), what));
    if (file.size() != p.mesh.triangles.size()) return changed;
    std::vector<bool> reversed(file.size());
    for (size_t t = 0; t < file.size(); ++t) {
        const std::array<uint32_t, 3>& s = p.mesh.triangles[t];
        if (s == file[t]) continue;
        if (s[0] != file[t][0] || s[1] != file[t][2] || s[2] != file[t][1]) return changed;
        reversed[t] = true;
    }
    return reversed;
}

/// The MIME type of an encoded image by its first bytes: PNG, JPEG, else `fallback`.
std::string sniffMimeType(const std::vector<unsigned char>& bytes, const std::string& fallback) {
    static const unsigned char kPng[] = {0x89, 'P', 'N', 'G'};
    if (bytes.size() >= 4 && std::equal(kPng, kPng + 4, bytes.begin())) return "image/png";
    if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return "image/jpeg";
    return fallback;
}

/// The bytes of the image file `path`, read only when it is a regular file.
Result<std::vector<unsigned char>> readImageFile(const std::string& path) {
    OCTEX_RETURN_IF_ERROR(detail::requireRegularFile(path).withContext(path));
    std::ifstream in(path, std::ios::binary);
    if (!in) return invalidData(path + ": cannot open the image file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return invalidData(path + ": cannot read the image file");
    return bytes;
}

/// The material fields of one role's map.
struct RoleMap {
    int* index;
    int* texCoord;
    tinygltf::ExtensionMap* extensions;
};

RoleMap roleMap(tinygltf::Material& m, GltfMapRole role) {
    switch (role) {
        case GltfMapRole::BaseColor: {
            tinygltf::TextureInfo& t = m.pbrMetallicRoughness.baseColorTexture;
            return {&t.index, &t.texCoord, &t.extensions};
        }
        case GltfMapRole::Emissive:
            return {&m.emissiveTexture.index, &m.emissiveTexture.texCoord, &m.emissiveTexture.extensions};
        case GltfMapRole::MetallicRoughness: {
            tinygltf::TextureInfo& t = m.pbrMetallicRoughness.metallicRoughnessTexture;
            return {&t.index, &t.texCoord, &t.extensions};
        }
        case GltfMapRole::Occlusion:
            return {&m.occlusionTexture.index, &m.occlusionTexture.texCoord, &m.occlusionTexture.extensions};
        case GltfMapRole::Normal:
            return {&m.normalTexture.index, &m.normalTexture.texCoord, &m.normalTexture.extensions};
    }
    return {nullptr, nullptr, nullptr};
}

/// Points `m`'s map of `role` at `texture` through TEXCOORD_`texCoord`, with
/// no KHR_texture_transform and the role's factor 1.
void setAtlasMap(tinygltf::Material& m, GltfMapRole role, int texture, int texCoord) {
    const RoleMap map = roleMap(m, role);
    *map.index = texture;
    *map.texCoord = texCoord;
    map.extensions->erase(kTextureTransform);
    switch (role) {
        case GltfMapRole::BaseColor: m.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0}; break;
        case GltfMapRole::Emissive: m.emissiveFactor = {1.0, 1.0, 1.0}; break;
        case GltfMapRole::MetallicRoughness:
            m.pbrMetallicRoughness.metallicFactor = 1.0;
            m.pbrMetallicRoughness.roughnessFactor = 1.0;
            break;
        case GltfMapRole::Occlusion: m.occlusionTexture.strength = 1.0; break;
        case GltfMapRole::Normal: m.normalTexture.scale = 1.0; break;
    }
}

/// Builds the output model from the source one.
class AtlasModel {
public:
    AtlasModel(const tinygltf::Model& source, const GltfScene& scene, GltfMapRole role)
        : m_source(source), m_scene(scene), m_role(role), m_out(source) {
        mergeBuffers();
        for (const GltfPrimitive& p : scene.primitives) m_replaced.insert({p.meshIndex, p.primitiveIndex});
        for (size_t m = 0; m < source.meshes.size(); ++m)
            for (size_t p = 0; p < source.meshes[m].primitives.size(); ++p)
                if (!m_replaced.count({static_cast<int>(m), static_cast<int>(p)}))
                    m_keptMaterials.insert(source.meshes[m].primitives[p].material);
    }

    /// Adds the atlas maps as images and textures: files named `names[j]`,
    /// or (names empty) buffer views of the one buffer.
    void addMaps(const std::vector<AtlasMapFile>& maps, const std::vector<std::string>& names) {
        tinygltf::Sampler sampler;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        m_out.samplers.push_back(sampler);
        const int samplerIndex = static_cast<int>(m_out.samplers.size() - 1);
        for (size_t j = 0; j < maps.size(); ++j) {
            tinygltf::Image image;
            image.name = "atlas" + std::to_string(j);
            if (names.empty()) {
                image.bufferView = addView(maps[j].bytes, -1);
                image.mimeType = maps[j].mimeType;
            } else {
                image.uri = encodeUri(names[j]);
            }
            m_out.images.push_back(image);
            tinygltf::Texture texture;
            texture.source = static_cast<int>(m_out.images.size() - 1);
            texture.sampler = samplerIndex;
            m_out.textures.push_back(texture);
            m_mapTextures.push_back(static_cast<int>(m_out.textures.size() - 1));
        }
    }

    /// Moves the source's image files into the buffer (the output is whole
    /// without the source's folder); InvalidData naming the file when one
    /// cannot be read or is neither PNG nor JPEG and has no MIME type.
    Status embedImageFiles(const std::string& sourceDir) {
        for (size_t i = 0; i < m_source.images.size(); ++i) {
            tinygltf::Image& image = m_out.images[i];
            if (image.uri.empty() || isDataUri(image.uri)) continue;
            const std::string path = resolveReference(sourceDir, percentDecode(image.uri));
            OCTEX_ASSIGN_OR_RETURN(const std::vector<unsigned char> bytes, readImageFile(path));
            image.mimeType = sniffMimeType(bytes, image.mimeType);
            if (image.mimeType.empty())
                return invalidData(path + ": image " + std::to_string(i) + " is neither PNG nor JPEG");
            image.bufferView = addView(bytes, -1);
            image.uri.clear();
        }
        return Status::ok();
    }

    /// Rebuilds scene primitive `index` over its atlas vertices.
    Status addPrimitive(size_t index, const AtlasPrimitiveUvs& atlas, const std::vector<bool>& reversed) {
        const GltfPrimitive& p = m_scene.primitives[index];
        const std::string what = m_scene.path + ": " + primitiveName(p, index);
        const tinygltf::Primitive& source =
            m_source.meshes[static_cast<size_t>(p.meshIndex)].primitives[static_cast<size_t>(p.primitiveIndex)];
        const int texCoord = static_cast<int>(p.uvSets.size());
        std::vector<tinygltf::Primitive>& replacements =
            m_replacements[instanceMesh(p.node, p.meshIndex)][p.primitiveIndex];

        std::map<uint32_t, std::vector<size_t>> trianglesByMap;
        for (size_t t = 0; t < atlas.triangles.size(); ++t) trianglesByMap[atlas.triangleMap[t]].push_back(t);
        for (const auto& [map, triangles] : trianglesByMap) {
            // This part's vertices: the atlas vertices its triangles use, in first use.
            std::vector<uint32_t> vertices;
            std::map<uint32_t, uint32_t> local;
            std::vector<uint32_t> indices;
            indices.reserve(triangles.size() * 3);
            for (size_t t : triangles) {
                std::array<uint32_t, 3> corners = atlas.triangles[t];
                if (reversed[t]) std::swap(corners[1], corners[2]);
                for (uint32_t v : corners) {
                    auto [it, added] = local.emplace(v, static_cast<uint32_t>(vertices.size()));
                    if (added) vertices.push_back(v);
                    indices.push_back(it->second);
                }
            }
            std::vector<uint32_t> sourceVertices(vertices.size());
            std::vector<std::array<float, 2>> uvs(vertices.size());
            for (size_t v = 0; v < vertices.size(); ++v) {
                sourceVertices[v] = atlas.sourceVertex[vertices[v]];
                uvs[v] = atlas.uvs[vertices[v]];
            }

            tinygltf::Primitive out = source;
            out.mode = TINYGLTF_MODE_TRIANGLES;
            out.indices =
                addAccessor(bytesOf(indices), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, false, indices.size());
            for (auto& [semantic, accessor] : out.attributes) {
                OCTEX_ASSIGN_OR_RETURN(accessor, gatheredAccessor(accessor, semantic, sourceVertices, what + ": "));
            }
            for (auto& target : out.targets)
                for (auto& [targetSemantic, targetAccessor] : target) {
                    OCTEX_ASSIGN_OR_RETURN(targetAccessor, gatheredAccessor(targetAccessor, targetSemantic,
                                                                            sourceVertices, what + ": target "));
                }
            const int uvAccessor = addAccessor(bytesOf(uvs), TINYGLTF_TARGET_ARRAY_BUFFER,
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, false, uvs.size());
            out.attributes["TEXCOORD_" + std::to_string(texCoord)] = uvAccessor;
            out.material = atlasMaterial(source.material, texCoord, map);
            replacements.push_back(std::move(out));
        }
        return Status::ok();
    }

    /// The model, every rebuilt primitive in its mesh; the one buffer named
    /// `bufferUri` ("" for a .glb's binary chunk).
    tinygltf::Model finish(const std::string& bufferUri) {
        for (auto& [mesh, byPrimitive] : m_replacements) {
            const tinygltf::Mesh& source = m_source.meshes[static_cast<size_t>(m_meshSource[mesh])];
            std::vector<tinygltf::Primitive> primitives;
            for (size_t p = 0; p < source.primitives.size(); ++p) {
                auto it = byPrimitive.find(static_cast<int>(p));
                if (it == byPrimitive.end())
                    primitives.push_back(source.primitives[p]);
                else
                    primitives.insert(primitives.end(), it->second.begin(), it->second.end());
            }
            m_out.meshes[static_cast<size_t>(mesh)].primitives = std::move(primitives);
        }
        dropUnreferencedData(m_out);  // the rebuilt primitives' old vertex data
        m_out.buffers[0].uri = bufferUri;
        m_out.asset.generator = std::string("octex ") + octexVersion() + " oct2atlas";
        return std::move(m_out);
    }

private:
    /// Every buffer of the source copied into one (a .glb holds one), each
    /// at a multiple of 4 bytes so every view keeps its alignment.
    void mergeBuffers() {
        tinygltf::Buffer merged;
        std::vector<size_t> start;
        for (const tinygltf::Buffer& b : m_source.buffers) {
            while (merged.data.size() % 4 != 0) merged.data.push_back(0);
            start.push_back(merged.data.size());
            merged.data.insert(merged.data.end(), b.data.begin(), b.data.end());
        }
        for (tinygltf::BufferView& view : m_out.bufferViews) {
            view.byteOffset += start[static_cast<size_t>(view.buffer)];
            view.buffer = 0;
        }
        m_out.buffers.assign(1, std::move(merged));
    }

    template <typename T>
    static std::vector<unsigned char> bytesOf(const std::vector<T>& items) {
        const auto* first = reinterpret_cast<const unsigned char*>(items.data());
        return std::vector<unsigned char>(first, first + items.size() * sizeof(T));
    }

    /// A buffer view over `bytes`, appended to the buffer 4-byte aligned.
    int addView(const std::vector<unsigned char>& bytes, int target) {
        std::vector<unsigned char>& data = m_out.buffers[0].data;
        while (data.size() % 4 != 0) data.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data.size();
        view.byteLength = bytes.size();
        view.target = target;
        data.insert(data.end(), bytes.begin(), bytes.end());
        m_out.bufferViews.push_back(view);
        return static_cast<int>(m_out.bufferViews.size() - 1);
    }

    int addAccessor(const std::vector<unsigned char>& bytes, int target, int componentType, int type, bool normalized,
                    size_t count) {
        tinygltf::Accessor accessor;
        accessor.bufferView = addView(bytes, target);
        accessor.componentType = componentType;
        accessor.type = type;
        accessor.normalized = normalized;
        accessor.count = count;
        m_out.accessors.push_back(accessor);
        return static_cast<int>(m_out.accessors.size() - 1);
    }

    /// A new accessor holding source accessor `index`'s elements of
    /// `vertices`, in that order; with min and max where the source has them,
    /// and always for POSITION.
    Result<int> gatheredAccessor(int index, const std::string& semantic, const std::vector<uint32_t>& vertices,
                                 const std::string& what) {
        auto cached = m_elements.find(index);
        if (cached == m_elements.end()) {
            OCTEX_ASSIGN_OR_RETURN(Elements e, readAccessorElements(m_source, index, what + semantic + ": "));
            cached = m_elements.emplace(index, std::move(e)).first;
        }
        const Elements& elements = cached->second;
        const tinygltf::Accessor& source = m_source.accessors[static_cast<size_t>(index)];
        const size_t size = elements.elementSize;
        std::vector<unsigned char> bytes(vertices.size() * size);
        for (size_t v = 0; v < vertices.size(); ++v) {
            if (vertices[v] >= elements.count)
                return invalidData(what + semantic + ": accessor " + std::to_string(index) + " has no element " +
                                   std::to_string(vertices[v]));
            std::copy_n(elements.bytes.data() + vertices[v] * size, size, bytes.data() + v * size);
        }
        const int made = addAccessor(bytes, TINYGLTF_TARGET_ARRAY_BUFFER, source.componentType, source.type,
                                     source.normalized, vertices.size());
        if (semantic == "POSITION" || !source.minValues.empty() || !source.maxValues.empty())
            setBounds(m_out.accessors[static_cast<size_t>(made)], bytes);
        return made;
    }

    /// Sets `accessor`'s min and max from its elements `bytes`, as stored.
    static void setBounds(tinygltf::Accessor& accessor, const std::vector<unsigned char>& bytes) {
        const size_t components = static_cast<size_t>(tinygltf::GetNumComponentsInType(accessor.type));
        const size_t componentSize =
            static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(accessor.componentType)));
        accessor.minValues.assign(components, 0.0);
        accessor.maxValues.assign(components, 0.0);
        for (size_t v = 0; v < accessor.count; ++v)
            for (size_t c = 0; c < components; ++c) {
                const double x =
                    storedComponent(bytes.data() + (v * components + c) * componentSize, accessor.componentType);
                accessor.minValues[c] = v == 0 ? x : std::min(accessor.minValues[c], x);
                accessor.maxValues[c] = v == 0 ? x : std::max(accessor.maxValues[c], x);
            }
    }

    /// The mesh `node` shows `mesh` through: the source mesh for its first
    /// instance, a copy (set on the node) for each further one.
    int instanceMesh(int node, int mesh) {
        auto [first, added] = m_firstInstance.emplace(mesh, node);
        if (added || first->second == node) {
            m_meshSource[mesh] = mesh;
            return mesh;
        }
        auto [it, cloned] = m_clones.emplace(std::make_pair(node, mesh), static_cast<int>(m_out.meshes.size()));
        if (cloned) {
            m_out.meshes.push_back(m_source.meshes[static_cast<size_t>(mesh)]);
            m_out.nodes[static_cast<size_t>(node)].mesh = it->second;
            m_meshSource[it->second] = mesh;
        }
        return it->second;
    }

    /// The material of a part reading atlas map `map` through TEXCOORD_`texCoord`
    /// whose source material is `material` (-1: the default material): the
    /// source material itself for the first such part when no kept primitive
    /// uses it, else a copy.
    int atlasMaterial(int material, int texCoord, uint32_t map) {
        const auto key = std::make_tuple(material, texCoord, map);
        auto found = m_materials.find(key);
        if (found != m_materials.end()) return found->second;
        int index;
        if (material >= 0 && !m_keptMaterials.count(material) && m_materialsTaken.insert(material).second) {
            index = material;
        } else {
            m_out.materials.push_back(material >= 0 ? m_source.materials[static_cast<size_t>(material)]
                                                    : tinygltf::Material());
            index = static_cast<int>(m_out.materials.size() - 1);
        }
        setAtlasMap(m_out.materials[static_cast<size_t>(index)], m_role, m_mapTextures[map], texCoord);
        m_materials.emplace(key, index);
        return index;
    }

    const tinygltf::Model& m_source;
    const GltfScene& m_scene;
    const GltfMapRole m_role;
    tinygltf::Model m_out;
    std::set<std::pair<int, int>> m_replaced;     ///< (mesh, primitive) of every scene primitive
    std::set<int> m_keptMaterials;                ///< the materials of primitives not rebuilt
    std::vector<int> m_mapTextures;               ///< per atlas map: its texture
    std::map<int, Elements> m_elements;           ///< source accessors read, by index
    std::map<int, int> m_firstInstance;           ///< mesh -> the node of its first instance
    std::map<std::pair<int, int>, int> m_clones;  ///< (node, mesh) -> its copy
    std::map<int, int> m_meshSource;              ///< output mesh -> the source mesh it copies
    /// output mesh -> source primitive index -> its rebuilt parts
    std::map<int, std::map<int, std::vector<tinygltf::Primitive>>> m_replacements;
    std::map<std::tuple<int, int, uint32_t>, int> m_materials;  ///< (source material, texCoord, map) -> material
    std::set<int> m_materialsTaken;                             ///< source materials already given their first part
};

/// Writes `model` and the atlas map files into `temp`, then moves them to `dir`, the .gltf last.
Status writeGltfFiles(const tinygltf::Model& model, const std::vector<AtlasMapFile>& maps,
                      const std::vector<std::string>& mapNames, const TempDir& temp, const std::string& dir,
                      const std::string& binName, const std::string& outName, const std::string& outPath) {
    for (size_t j = 0; j < maps.size(); ++j)
        OCTEX_RETURN_IF_ERROR(writeWholeFile(temp.file(mapNames[j]), maps[j].bytes).withContext(outPath));
    const std::string tempGltf = temp.file(outName);
    const std::string tempBin = temp.file(model.buffers[0].uri);  // tinygltf saves it under its URI
    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(nullptr, nullptr);  // keep every image's URI or buffer view
    if (!writer.WriteGltfSceneToFile(&model, tempGltf, /*embedImages=*/false, /*embedBuffers=*/false,
                                     /*prettyPrint=*/true, /*writeBinary=*/false))
        return ioError(outPath + ": cannot write the glTF files");
    OCTEX_ASSIGN_OR_RETURN(const uintmax_t binSize, writtenSize(tempBin, dir + "/" + binName));
    if (binSize != model.buffers[0].data.size())
        return ioError(dir + "/" + binName + ": cannot write: the file is incomplete");
    OCTEX_ASSIGN_OR_RETURN(const uintmax_t gltfSize, writtenSize(tempGltf, outPath));
    if (gltfSize == 0) return ioError(outPath + ": cannot write: the file is incomplete");
    OCTEX_RETURN_IF_ERROR(moveInto(tempBin, dir + "/" + binName));
    for (const std::string& name : mapNames) OCTEX_RETURN_IF_ERROR(moveInto(temp.file(name), dir + "/" + name));
    return moveInto(tempGltf, outPath);
}

Status writeGlbFile(const tinygltf::Model& model, const TempDir& temp, const std::string& outName,
                    const std::string& outPath) {
    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    writer.SetImageWriter(nullptr, nullptr);
    if (!writer.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/false, /*writeBinary=*/true) || !stream)
        return ioError(outPath + ": cannot encode the glb");
    const std::string glb = stream.str();
    const std::string tempGlb = temp.file(outName);
    OCTEX_RETURN_IF_ERROR(writeWholeFile(tempGlb, std::vector<uint8_t>(glb.begin(), glb.end())).withContext(outPath));
    return moveInto(tempGlb, outPath);
}

}  // namespace

Status writeAtlasGltf(const GltfScene& scene, const std::vector<AtlasPrimitiveUvs>& primitives,
                      const std::vector<AtlasMapFile>& maps, GltfMapRole role, const std::string& outPath) {
    const fs::path out(outPath);
    const bool glb = lowercase(out.extension().string()) == ".glb";
    OCTEX_RETURN_IF_ERROR(checkArguments(scene, primitives, maps, outPath, glb));
    const std::string outName = out.filename().string();
    const std::string stem = out.stem().string();
    const std::string dir = out.has_parent_path() ? out.parent_path().string() : std::string(".");

    // The source: the glTF file again, or (an OBJ, subdivided meshes) a model of the scene as loaded.
    ModelFileAccess access;
    tinygltf::Model source;
    GltfScene renumbered;
    const bool ownPrimitives = scene.format == "gltf" && scene.subdividedPrimitives == 0;
    if (ownPrimitives)
        OCTEX_RETURN_IF_ERROR(loadTinyGltfModel(scene.path, scene.allowOutsidePaths, access, source)
                                  .withContext(scene.path));
    else
        source = sceneModel(scene, renumbered);
    const GltfScene& written = ownPrimitives ? scene : renumbered;
    std::vector<std::vector<bool>> reversed;
    for (size_t i = 0; i < written.primitives.size(); ++i) {
        OCTEX_ASSIGN_OR_RETURN(std::vector<bool> r,
                               reversedTriangles(source, written.primitives[i],
                                                 scene.path + ": " + primitiveName(written.primitives[i], i)));
        reversed.push_back(std::move(r));
    }

    std::vector<std::string> mapNames;
    if (!glb)
        for (size_t j = 0; j < maps.size(); ++j)
            mapNames.push_back(stem + "_atlas" + std::to_string(j) + "." + mapExtension(maps[j].mimeType));
    AtlasModel builder(source, written, role);
    builder.addMaps(maps, mapNames);
    OCTEX_RETURN_IF_ERROR(builder.embedImageFiles(access.baseDir));
    for (size_t i = 0; i < written.primitives.size(); ++i)
        OCTEX_RETURN_IF_ERROR(builder.addPrimitive(i, primitives[i], reversed[i]));
    const std::string binName = stem + ".bin";
    const tinygltf::Model model = builder.finish(glb ? std::string() : encodeUri(binName));

    OCTEX_ASSIGN_OR_RETURN(const TempDir temp, TempDir::create(dir, outName, outPath));
    if (glb) return writeGlbFile(model, temp, outName, outPath);
    return writeGltfFiles(model, maps, mapNames, temp, dir, binName, outName, outPath);
}

}  // namespace octex
