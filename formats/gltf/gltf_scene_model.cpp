// sceneModel (gltf_scene_model.h).
#include "gltf_scene_model.h"

#include <string>
#include <vector>

#include "gltf_output_files.h"

namespace octex::gltf_detail {

namespace {

class SceneModel {
public:
    explicit SceneModel(const GltfScene& scene) : m_scene(scene) { m_model.buffers.emplace_back(); }

    tinygltf::Model build(GltfScene& renumbered) {
        m_model.asset.version = "2.0";
        for (const GltfMaterial& m : m_scene.materials) m_model.materials.push_back(material(m));
        tinygltf::Scene root;
        renumbered = m_scene;
        for (size_t i = 0; i < m_scene.primitives.size(); ++i) {
            const GltfPrimitive& p = m_scene.primitives[i];
            const std::vector<std::array<float, 3>>& geometry =
                p.posedPositions.empty() ? p.mesh.positions : p.posedPositions;
            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.material = p.material;
            prim.attributes["POSITION"] = accessor(geometry, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
            for (size_t s = 0; s < p.uvSets.size(); ++s)
                prim.attributes["TEXCOORD_" + std::to_string(s)] =
                    accessor(p.uvSets[s], TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
            std::vector<uint32_t> indices;
            for (const auto& t : p.mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
            prim.indices = accessor(indices, TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            tinygltf::Mesh mesh;
            mesh.name = p.meshName;
            mesh.primitives.push_back(prim);
            m_model.meshes.push_back(mesh);
            tinygltf::Node node;
            node.name = p.nodeName.empty() ? p.meshName : p.nodeName;
            node.mesh = int(i);
            m_model.nodes.push_back(node);
            root.nodes.push_back(int(i));
            GltfPrimitive& r = renumbered.primitives[i];
            r.node = r.meshIndex = int(i);
            r.primitiveIndex = 0;
        }
        m_model.scenes.push_back(root);
        m_model.defaultScene = 0;
        return std::move(m_model);
    }

private:
    int view(const void* data, size_t bytes, int target) {
        std::vector<unsigned char>& buffer = m_model.buffers[0].data;
        while (buffer.size() % 4 != 0) buffer.push_back(0);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = buffer.size();
        v.byteLength = bytes;
        v.target = target;
        const auto* first = static_cast<const unsigned char*>(data);
        buffer.insert(buffer.end(), first, first + bytes);
        m_model.bufferViews.push_back(v);
        return int(m_model.bufferViews.size() - 1);
    }

    template <class T>
    int accessor(const std::vector<T>& items, int type, int target) {
        tinygltf::Accessor a;
        a.bufferView = view(items.data(), items.size() * sizeof(T), target);
        a.componentType =
            std::is_same_v<T, uint32_t> ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT : TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.type = type;
        a.count = items.size();
        if constexpr (!std::is_same_v<T, uint32_t>) {
            const size_t n = std::tuple_size<T>::value;
            a.minValues.assign(n, 0.0);
            a.maxValues.assign(n, 0.0);
            for (size_t v = 0; v < items.size(); ++v)
                for (size_t c = 0; c < n; ++c) {
                    a.minValues[c] = v == 0 ? items[v][c] : std::min(a.minValues[c], double(items[v][c]));
                    a.maxValues[c] = v == 0 ? items[v][c] : std::max(a.maxValues[c], double(items[v][c]));
                }
        }
        m_model.accessors.push_back(a);
        return int(m_model.accessors.size() - 1);
    }

    // The texture of a map: an image by its file, or by its bytes in the buffer.
    tinygltf::TextureInfo texture(const GltfTextureRef& ref) {
        tinygltf::Image image;
        if (!ref.encodedBytes.empty()) {
            image.bufferView = view(ref.encodedBytes.data(), ref.encodedBytes.size(), -1);
            image.mimeType = ref.mimeType;
        } else {
            image.uri = encodeUri(ref.imagePath);
        }
        m_model.images.push_back(image);
        tinygltf::Sampler sampler;
        sampler.wrapS = ref.wrapS;
        sampler.wrapT = ref.wrapT;
        m_model.samplers.push_back(sampler);
        tinygltf::Texture t;
        t.source = int(m_model.images.size() - 1);
        t.sampler = int(m_model.samplers.size() - 1);
        m_model.textures.push_back(t);
        tinygltf::TextureInfo info;
        info.index = int(m_model.textures.size() - 1);
        info.texCoord = ref.uvSet();
        return info;
    }

    tinygltf::Material material(const GltfMaterial& m) {
        tinygltf::Material out;
        out.name = m.name;
        out.doubleSided = m.doubleSided;
        out.pbrMetallicRoughness.baseColorFactor.assign(m.baseColorFactor.begin(), m.baseColorFactor.end());
        out.pbrMetallicRoughness.metallicFactor = m.metallicFactor;
        out.pbrMetallicRoughness.roughnessFactor = m.roughnessFactor;
        out.emissiveFactor.assign(m.emissiveFactor.begin(), m.emissiveFactor.end());
        if (m.baseColor) out.pbrMetallicRoughness.baseColorTexture = texture(*m.baseColor);
        if (m.metallicRoughness) out.pbrMetallicRoughness.metallicRoughnessTexture = texture(*m.metallicRoughness);
        if (m.emissive) out.emissiveTexture = texture(*m.emissive);
        if (m.occlusion) {
            const tinygltf::TextureInfo info = texture(*m.occlusion);
            out.occlusionTexture.index = info.index;
            out.occlusionTexture.texCoord = info.texCoord;
            out.occlusionTexture.strength = m.occlusionStrength;
        }
        if (m.normal) {
            const tinygltf::TextureInfo info = texture(*m.normal);
            out.normalTexture.index = info.index;
            out.normalTexture.texCoord = info.texCoord;
            out.normalTexture.scale = m.normalScale;
        }
        return out;
    }

    const GltfScene& m_scene;
    tinygltf::Model m_model;
};

}  // namespace

tinygltf::Model sceneModel(const GltfScene& scene, GltfScene& renumbered) {
    return SceneModel(scene).build(renumbered);
}

}  // namespace octex::gltf_detail
