// dropUnreferencedData (gltf_compact.h).
#include "gltf_compact.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace octex::gltf_detail {

namespace {

bool safeExtension(const std::string& name) {
    return name == "KHR_texture_transform" || name == "KHR_mesh_quantization" || name == "KHR_texture_basisu" ||
           name.rfind("KHR_materials_", 0) == 0;
}

// old index -> new index (-1: dropped), from which old indices are kept.
std::vector<int> renumbering(const std::vector<bool>& kept) {
    std::vector<int> to(kept.size(), -1);
    int next = 0;
    for (size_t i = 0; i < kept.size(); ++i)
        if (kept[i]) to[i] = next++;
    return to;
}

void mark(std::vector<bool>& used, int index) {
    if (index >= 0 && size_t(index) < used.size()) used[size_t(index)] = true;
}

int renumbered(const std::vector<int>& to, int index) {
    return index >= 0 && size_t(index) < to.size() ? to[size_t(index)] : index;
}

}  // namespace

bool dropUnreferencedData(tinygltf::Model& model) {
    if (model.buffers.size() != 1) return false;
    for (const std::string& name : model.extensionsUsed)
        if (!safeExtension(name)) return false;

    std::vector<bool> usedAccessors(model.accessors.size(), false);
    for (const tinygltf::Mesh& mesh : model.meshes)
        for (const tinygltf::Primitive& p : mesh.primitives) {
            mark(usedAccessors, p.indices);
            for (const auto& [semantic, accessor] : p.attributes) mark(usedAccessors, accessor);
            for (const auto& target : p.targets)
                for (const auto& [semantic, accessor] : target) mark(usedAccessors, accessor);
        }
    for (const tinygltf::Skin& skin : model.skins) mark(usedAccessors, skin.inverseBindMatrices);
    for (const tinygltf::Animation& animation : model.animations)
        for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
            mark(usedAccessors, sampler.input);
            mark(usedAccessors, sampler.output);
        }
    const std::vector<int> accessorTo = renumbering(usedAccessors);
    std::vector<tinygltf::Accessor> accessors;
    for (size_t i = 0; i < model.accessors.size(); ++i)
        if (usedAccessors[i]) accessors.push_back(model.accessors[i]);
    model.accessors = std::move(accessors);
    for (tinygltf::Mesh& mesh : model.meshes)
        for (tinygltf::Primitive& p : mesh.primitives) {
            p.indices = renumbered(accessorTo, p.indices);
            for (auto& [semantic, accessor] : p.attributes) accessor = renumbered(accessorTo, accessor);
            for (auto& target : p.targets)
                for (auto& [semantic, accessor] : target) accessor = renumbered(accessorTo, accessor);
        }
    for (tinygltf::Skin& skin : model.skins)
        skin.inverseBindMatrices = renumbered(accessorTo, skin.inverseBindMatrices);
    for (tinygltf::Animation& animation : model.animations)
        for (tinygltf::AnimationSampler& sampler : animation.samplers) {
            sampler.input = renumbered(accessorTo, sampler.input);
            sampler.output = renumbered(accessorTo, sampler.output);
        }

    std::vector<bool> usedViews(model.bufferViews.size(), false);
    for (const tinygltf::Accessor& a : model.accessors) {
        mark(usedViews, a.bufferView);
        if (a.sparse.isSparse) {
            mark(usedViews, a.sparse.indices.bufferView);
            mark(usedViews, a.sparse.values.bufferView);
        }
    }
    for (const tinygltf::Image& image : model.images) mark(usedViews, image.bufferView);
    const std::vector<int> viewTo = renumbering(usedViews);
    std::vector<unsigned char>& data = model.buffers[0].data;
    std::vector<unsigned char> kept;
    std::vector<tinygltf::BufferView> views;
    for (size_t i = 0; i < model.bufferViews.size(); ++i) {
        if (!usedViews[i]) continue;
        tinygltf::BufferView v = model.bufferViews[i];
        while (kept.size() % 4 != 0) kept.push_back(0);
        const size_t end = std::min(data.size(), v.byteOffset + v.byteLength);
        const size_t start = std::min(v.byteOffset, end);
        v.byteOffset = kept.size();
        kept.insert(kept.end(), data.begin() + std::ptrdiff_t(start), data.begin() + std::ptrdiff_t(end));
        views.push_back(v);
    }
    data = std::move(kept);
    model.bufferViews = std::move(views);
    for (tinygltf::Accessor& a : model.accessors) {
        a.bufferView = renumbered(viewTo, a.bufferView);
        if (a.sparse.isSparse) {
            a.sparse.indices.bufferView = renumbered(viewTo, a.sparse.indices.bufferView);
            a.sparse.values.bufferView = renumbered(viewTo, a.sparse.values.bufferView);
        }
    }
    for (tinygltf::Image& image : model.images) image.bufferView = renumbered(viewTo, image.bufferView);
    return true;
}

}  // namespace octex::gltf_detail
