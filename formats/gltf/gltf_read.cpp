// The tinygltf reader adapter (DESIGN.md §10: tinygltf types stay in formats/gltf).
#include "octex/gltf_read.h"

#include "../scene/scene_finish.h"
#include "gltf_accessor.h"
#include "gltf_file_access.h"
#include "gltf_model_load.h"
#include "gltf_pose.h"
#include "gltf_tangents.h"
#include "gltf_transform.h"
#include "gltf_triangles.h"
#include "gltf_uri.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

namespace octex {

std::array<double, 2> GltfTextureTransform::apply(const std::array<double, 2>& uv) const {
    const double c = std::cos(rotation), s = std::sin(rotation);
    const double x = uv[0] * scale[0], y = uv[1] * scale[1];
    return {{c * x + s * y + offset[0], -s * x + c * y + offset[1]}};
}

const GltfTextureRef* GltfMaterial::map(GltfMapRole role) const {
    const std::optional<GltfTextureRef>* m = nullptr;
    switch (role) {
        case GltfMapRole::BaseColor: m = &baseColor; break;
        case GltfMapRole::Emissive: m = &emissive; break;
        case GltfMapRole::MetallicRoughness: m = &metallicRoughness; break;
        case GltfMapRole::Occlusion: m = &occlusion; break;
        case GltfMapRole::Normal: m = &normal; break;
    }
    return m && m->has_value() ? &**m : nullptr;
}

uint64_t GltfScene::triangleCount() const {
    uint64_t n = 0;
    for (const GltfPrimitive& p : primitives) n += p.mesh.triangles.size();
    return n;
}

namespace {

using namespace gltf_detail;

double numberAt(const tinygltf::Value& v, int i, double fallback) {
    if (!v.IsArray() || i >= static_cast<int>(v.ArrayLen())) return fallback;
    const tinygltf::Value& e = v.Get(i);
    return e.IsNumber() ? e.GetNumberAsDouble() : fallback;
}

Result<GltfTextureRef> textureRef(const tinygltf::Model& model, const std::string& baseDir, int textureIndex,
                                  int texCoord, const tinygltf::ExtensionMap& extensions, const std::string& what) {
    if (textureIndex < 0 || static_cast<size_t>(textureIndex) >= model.textures.size())
        return invalidData(what + ": texture " + std::to_string(textureIndex) + " does not exist");
    const tinygltf::Texture& tex = model.textures[static_cast<size_t>(textureIndex)];
    GltfTextureRef ref;
    ref.texture = textureIndex;
    ref.texCoord = texCoord;
    if (tex.source < 0 || static_cast<size_t>(tex.source) >= model.images.size())
        return invalidData(what + ": texture " + std::to_string(textureIndex) + " has no image");
    ref.image = tex.source;
    const tinygltf::Image& img = model.images[static_cast<size_t>(tex.source)];
    ref.mimeType = img.mimeType;
    if (!img.uri.empty()) {
        ref.imagePath = resolveReference(baseDir, percentDecode(img.uri));
    } else {
        ref.encodedBytes.assign(img.image.begin(), img.image.end());
        if (ref.encodedBytes.empty())
            return invalidData(what + ": image " + std::to_string(tex.source) + " has no data");
    }
    if (tex.sampler >= 0) {
        if (static_cast<size_t>(tex.sampler) >= model.samplers.size())
            return invalidData(what + ": sampler " + std::to_string(tex.sampler) + " does not exist");
        const tinygltf::Sampler& s = model.samplers[static_cast<size_t>(tex.sampler)];
        ref.wrapS = s.wrapS;
        ref.wrapT = s.wrapT;
    }
    auto it = extensions.find("KHR_texture_transform");
    if (it != extensions.end() && it->second.IsObject()) {
        const tinygltf::Value& e = it->second;
        GltfTextureTransform t;
        if (e.Has("offset")) t.offset = {{numberAt(e.Get("offset"), 0, 0.0), numberAt(e.Get("offset"), 1, 0.0)}};
        if (e.Has("scale")) t.scale = {{numberAt(e.Get("scale"), 0, 1.0), numberAt(e.Get("scale"), 1, 1.0)}};
        if (e.Has("rotation") && e.Get("rotation").IsNumber()) t.rotation = e.Get("rotation").GetNumberAsDouble();
        if (e.Has("texCoord") && e.Get("texCoord").IsNumber()) t.texCoord = e.Get("texCoord").GetNumberAsInt();
        ref.transform = t;
    }
    return ref;
}

Result<GltfMaterial> material(const tinygltf::Model& model, const std::string& baseDir, size_t index) {
    const tinygltf::Material& m = model.materials[index];
    const std::string what = "material " + std::to_string(index);
    GltfMaterial out;
    out.name = m.name;
    out.doubleSided = m.doubleSided;
    const auto& pbr = m.pbrMetallicRoughness;
    for (size_t i = 0; i < 4 && i < pbr.baseColorFactor.size(); ++i) out.baseColorFactor[i] = pbr.baseColorFactor[i];
    for (size_t i = 0; i < 3 && i < m.emissiveFactor.size(); ++i) out.emissiveFactor[i] = m.emissiveFactor[i];
    out.metallicFactor = pbr.metallicFactor;
    out.roughnessFactor = pbr.roughnessFactor;
    out.occlusionStrength = m.occlusionTexture.strength;
    if (pbr.baseColorTexture.index >= 0) {
        OCTEX_ASSIGN_OR_RETURN(out.baseColor,
                               textureRef(model, baseDir, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                          pbr.baseColorTexture.extensions, what + " baseColor"));
    }
    if (m.emissiveTexture.index >= 0) {
        OCTEX_ASSIGN_OR_RETURN(out.emissive,
                               textureRef(model, baseDir, m.emissiveTexture.index, m.emissiveTexture.texCoord,
                                          m.emissiveTexture.extensions, what + " emissive"));
    }
    if (pbr.metallicRoughnessTexture.index >= 0) {
        OCTEX_ASSIGN_OR_RETURN(out.metallicRoughness,
                               textureRef(model, baseDir, pbr.metallicRoughnessTexture.index,
                                          pbr.metallicRoughnessTexture.texCoord,
                                          pbr.metallicRoughnessTexture.extensions, what + " metallicRoughness"));
    }
    if (m.occlusionTexture.index >= 0) {
        OCTEX_ASSIGN_OR_RETURN(out.occlusion,
                               textureRef(model, baseDir, m.occlusionTexture.index, m.occlusionTexture.texCoord,
                                          m.occlusionTexture.extensions, what + " occlusion"));
    }
    if (m.normalTexture.index >= 0) {
        OCTEX_ASSIGN_OR_RETURN(out.normal, textureRef(model, baseDir, m.normalTexture.index, m.normalTexture.texCoord,
                                                      m.normalTexture.extensions, what + " normal"));
        out.normalScale = m.normalTexture.scale;
    }
    return out;
}

/// Whether the file declares `name` in extensionsUsed or extensionsRequired.
bool usesExtension(const tinygltf::Model& model, const std::string& name) {
    return std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), name) != model.extensionsUsed.end() ||
           std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), name) !=
               model.extensionsRequired.end();
}

class Loader {
public:
    /// `posedWorld`: empty, or the posed world matrix of every node.
    Loader(const tinygltf::Model& model, std::vector<Mat4> world, std::vector<Mat4> posedWorld, GltfScene& scene)
        : m_model(model),
          m_world(std::move(world)),
          m_posedWorld(std::move(posedWorld)),
          m_scene(scene),
          m_meshQuantization(usesExtension(model, "KHR_mesh_quantization")) {}

    Status primitive(int nodeIndex, int meshIndex, int primIndex) {
        const tinygltf::Mesh& mesh = m_model.meshes[static_cast<size_t>(meshIndex)];
        const tinygltf::Primitive& prim = mesh.primitives[static_cast<size_t>(primIndex)];
        const std::string ctx = "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(primIndex);
        const std::string actx = ctx + ": ";
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            ++m_scene.skippedPrimitives;
            return Status::ok();
        }
        auto posIt = prim.attributes.find("POSITION");
        if (posIt == prim.attributes.end()) return invalidData(ctx + ": no POSITION attribute");
        OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, posIt->second, "POSITION", m_meshQuantization, actx));
        OCTEX_ASSIGN_OR_RETURN(Values pos, readAccessor(m_model, posIt->second, actx));
        const size_t n = pos.count;

        GltfPrimitive out;
        out.meshIndex = meshIndex;
        out.primitiveIndex = primIndex;
        out.node = nodeIndex;
        out.meshName = mesh.name;
        if (nodeIndex >= 0 && size_t(nodeIndex) < m_model.nodes.size())
            out.nodeName = m_model.nodes[size_t(nodeIndex)].name;
        out.material = prim.material;
        if (prim.material >= static_cast<int>(m_scene.materials.size()))
            return invalidData(ctx + ": material " + std::to_string(prim.material) + " does not exist");

        OCTEX_ASSIGN_OR_RETURN(TriangleList tris, fileTriangles(m_model, prim, n, ctx));
        if (tris.empty()) {
            ++m_scene.skippedPrimitives;
            return Status::ok();
        }

        std::optional<Values> normals;
        auto nIt = prim.attributes.find("NORMAL");
        if (nIt != prim.attributes.end()) {
            OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, nIt->second, "NORMAL", m_meshQuantization, actx));
            OCTEX_ASSIGN_OR_RETURN(Values nv, readAccessor(m_model, nIt->second, actx + "NORMAL: "));
            if (nv.components != 3 || nv.count != n)
                return invalidData(ctx + ": NORMAL is not VEC3 with one per vertex");
            normals = std::move(nv);
        }
        std::optional<Values> tangents;
        auto tIt = prim.attributes.find("TANGENT");
        if (tIt != prim.attributes.end()) {
            OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, tIt->second, "TANGENT", m_meshQuantization, actx));
            OCTEX_ASSIGN_OR_RETURN(Values tv, readAccessor(m_model, tIt->second, actx + "TANGENT: "));
            if (tv.components != 4 || tv.count != n)
                return invalidData(ctx + ": TANGENT is not VEC4 with one per vertex");
            tangents = std::move(tv);
        }
        for (int set = 0;; ++set) {
            auto it = prim.attributes.find("TEXCOORD_" + std::to_string(set));
            if (it == prim.attributes.end()) break;
            OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, it->second, it->first, m_meshQuantization, actx));
            OCTEX_ASSIGN_OR_RETURN(Values uv,
                                   readAccessor(m_model, it->second, actx + "TEXCOORD_" + std::to_string(set) + ": "));
            if (uv.components != 2 || uv.count != n)
                return invalidData(ctx + ": TEXCOORD_" + std::to_string(set) + " is not VEC2 with one per vertex");
            std::vector<std::array<float, 2>> uvs(n);
            for (size_t i = 0; i < n; ++i) {
                uvs[i] = {{static_cast<float>(uv.at(i, 0)), static_cast<float>(uv.at(i, 1))}};
                if (!std::isfinite(uvs[i][0]) || !std::isfinite(uvs[i][1]))
                    return invalidData(ctx + ": TEXCOORD_" + std::to_string(set) + " vertex " + std::to_string(i) +
                                       " is not finite");
            }
            out.uvSets.push_back(std::move(uvs));
        }
        if (prim.material >= 0) {
            const GltfMaterial& mat = m_scene.materials[static_cast<size_t>(prim.material)];
            const std::pair<GltfMapRole, const char*> roles[] = {{GltfMapRole::BaseColor, "baseColor"},
                                                                 {GltfMapRole::Emissive, "emissive"},
                                                                 {GltfMapRole::MetallicRoughness, "metallicRoughness"},
                                                                 {GltfMapRole::Occlusion, "occlusion"},
                                                                 {GltfMapRole::Normal, "normal"}};
            for (const auto& [role, name] : roles) {
                const GltfTextureRef* ref = mat.map(role);
                if (ref && (ref->uvSet() < 0 || static_cast<size_t>(ref->uvSet()) >= out.uvSets.size()))
                    return invalidData(ctx + ": material " + std::to_string(prim.material) + "'s " + name +
                                       " map needs TEXCOORD_" + std::to_string(ref->uvSet()) +
                                       ", which the primitive lacks");
            }
        }

        // Per-vertex texture-space matrices.
        const tinygltf::Node& node = m_model.nodes[static_cast<size_t>(nodeIndex)];
        const Mat4& nodeWorld = m_world[static_cast<size_t>(nodeIndex)];
        std::vector<Mat4> skinMats;  // empty: every vertex uses nodeWorld
        if (node.skin >= 0) OCTEX_RETURN_IF_ERROR(skinMatrices(m_world, node, prim, n, ctx, nodeWorld, skinMats));
        const bool nodeMirrored = det3(nodeWorld) < 0;
        OCTEX_RETURN_IF_ERROR(transformVertices(nodeWorld, skinMats, pos, normals, ctx + ": position ",
                                                out.mesh.positions, out.mesh.normals));
        if (!m_posedWorld.empty()) {
            const Mat4& posedNode = m_posedWorld[static_cast<size_t>(nodeIndex)];
            std::vector<Mat4> posedSkin;
            if (node.skin >= 0)
                OCTEX_RETURN_IF_ERROR(skinMatrices(m_posedWorld, node, prim, n, ctx, posedNode, posedSkin));
            OCTEX_RETURN_IF_ERROR(transformVertices(posedNode, posedSkin, pos, normals, ctx + ": posed position ",
                                                    out.posedPositions, out.posedNormals));
        }
        for (auto& t : tris) {
            bool mirrored = nodeMirrored;
            if (!skinMats.empty()) mirrored = det3(skinMats[t[0]]) + det3(skinMats[t[1]]) + det3(skinMats[t[2]]) < 0;
            if (mirrored) std::swap(t[1], t[2]);
        }
        out.mesh.triangles = std::move(tris);
        const GltfTextureRef* normalMap =
            prim.material >= 0 ? m_scene.materials[static_cast<size_t>(prim.material)].map(GltfMapRole::Normal)
                               : nullptr;
        if (tangents) {
            OCTEX_RETURN_IF_ERROR(textureSpaceTangents(nodeWorld, skinMats, *tangents, out.mesh.normals,
                                                       ctx + ": TANGENT of vertex ", out.tangents));
        } else if (normalMap) {
            // In texture space directly: positions, normals and winding are final here.
            out.tangents = generateTangents(out.mesh, out.uvSets[static_cast<size_t>(normalMap->uvSet())],
                                            normalMap->transform ? &*normalMap->transform : nullptr);
        }
        m_scene.primitives.push_back(std::move(out));
        return Status::ok();
    }

private:
    /// Each vertex through its skin matrix (or nodeWorld when there are none),
    /// normals through the matching normal matrix; `what` + index names a
    /// position that is not finite as float.
    static Status transformVertices(const Mat4& nodeWorld, const std::vector<Mat4>& skinMats, const Values& pos,
                                    const std::optional<Values>& normals, const std::string& what,
                                    std::vector<std::array<float, 3>>& outPos,
                                    std::vector<std::array<float, 3>>& outNormals) {
        const size_t n = pos.count;
        const std::array<double, 9> nodeNormal = normalMatrix(nodeWorld);
        outPos.resize(n);
        if (normals) outNormals.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const Mat4& m = skinMats.empty() ? nodeWorld : skinMats[i];
            const Vec3 p = transformPoint(m, {{pos.at(i, 0), pos.at(i, 1), pos.at(i, 2)}});
            for (int c = 0; c < 3; ++c) {
                const float f = static_cast<float>(p[static_cast<size_t>(c)]);
                if (!std::isfinite(f)) return invalidData(what + std::to_string(i) + " is not finite");
                outPos[i][static_cast<size_t>(c)] = f;
            }
            if (normals) {
                const Vec3 nn = transformNormal(skinMats.empty() ? nodeNormal : normalMatrix(m),
                                                {{normals->at(i, 0), normals->at(i, 1), normals->at(i, 2)}});
                outNormals[i] = {{static_cast<float>(nn[0]), static_cast<float>(nn[1]), static_cast<float>(nn[2])}};
            }
        }
        return Status::ok();
    }

    /// Per-vertex skin matrices with the joints at `world`; `out` stays empty
    /// when the primitive has no JOINTS_0 / WEIGHTS_0.
    Status skinMatrices(const std::vector<Mat4>& world, const tinygltf::Node& node, const tinygltf::Primitive& prim,
                        size_t n, const std::string& ctx, const Mat4& nodeWorld, std::vector<Mat4>& out) {
        if (static_cast<size_t>(node.skin) >= m_model.skins.size())
            return invalidData(ctx + ": skin " + std::to_string(node.skin) + " does not exist");
        const tinygltf::Skin& skin = m_model.skins[static_cast<size_t>(node.skin)];
        const std::string sctx = ctx + ": skin " + std::to_string(node.skin);
        auto jIt = prim.attributes.find("JOINTS_0");
        auto wIt = prim.attributes.find("WEIGHTS_0");
        if (jIt == prim.attributes.end() || wIt == prim.attributes.end()) return Status::ok();  // not skinned
        std::vector<Mat4> jointMats(skin.joints.size(), kIdentity);
        std::optional<Values> ibm;
        if (skin.inverseBindMatrices >= 0) {
            OCTEX_ASSIGN_OR_RETURN(Values v,
                                   readAccessor(m_model, skin.inverseBindMatrices, sctx + ": inverse bind matrices "));
            if (v.components != 16 || v.count < skin.joints.size())
                return invalidData(sctx + ": inverse bind matrices are not one MAT4 per joint");
            ibm = std::move(v);
        }
        for (size_t j = 0; j < skin.joints.size(); ++j) {
            const int jn = skin.joints[j];
            if (jn < 0 || static_cast<size_t>(jn) >= world.size())
                return invalidData(sctx + ": joint node " + std::to_string(jn) + " does not exist");
            Mat4 inv = kIdentity;
            if (ibm)
                for (int k = 0; k < 16; ++k) inv[static_cast<size_t>(k)] = ibm->at(j, k);
            jointMats[j] = mul(world[static_cast<size_t>(jn)], inv);
        }
        OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, jIt->second, "JOINTS_0", m_meshQuantization, ctx + ": "));
        OCTEX_RETURN_IF_ERROR(checkAttributeFormat(m_model, wIt->second, "WEIGHTS_0", m_meshQuantization, ctx + ": "));
        OCTEX_ASSIGN_OR_RETURN(Values joints, readAccessor(m_model, jIt->second, ctx + ": JOINTS_0: "));
        OCTEX_ASSIGN_OR_RETURN(Values weights, readAccessor(m_model, wIt->second, ctx + ": WEIGHTS_0: "));
        if (joints.components != 4 || weights.components != 4 || joints.count != n || weights.count != n)
            return invalidData(ctx + ": JOINTS_0 / WEIGHTS_0 are not VEC4 with one per vertex");
        out.assign(n, kIdentity);
        for (size_t i = 0; i < n; ++i) {
            Mat4 m{};
            double sum = 0;
            for (int k = 0; k < 4; ++k) {
                const double w = weights.at(i, k);
                if (!std::isfinite(w))
                    return invalidData(ctx + ": WEIGHTS_0 of vertex " + std::to_string(i) + " is not finite");
                if (w == 0) continue;
                const double jd = joints.at(i, k);
                if (!(jd >= 0 && jd < static_cast<double>(jointMats.size())))
                    return invalidData(ctx + ": vertex " + std::to_string(i) + " names joint " +
                                       std::to_string(static_cast<int64_t>(jd)) + ", past the skin's " +
                                       std::to_string(jointMats.size()) + " joints");
                const Mat4& jm = jointMats[static_cast<size_t>(jd)];
                for (size_t e = 0; e < 16; ++e) m[e] += w * jm[e];
                sum += w;
            }
            if (sum > 0 && std::isfinite(sum)) {
                for (double& e : m) e /= sum;
                out[i] = m;
            } else {
                out[i] = nodeWorld;
            }
        }
        return Status::ok();
    }

    const tinygltf::Model& m_model;
    std::vector<Mat4> m_world;
    std::vector<Mat4> m_posedWorld;
    GltfScene& m_scene;
    const bool m_meshQuantization;  ///< the file uses KHR_mesh_quantization: integer attributes allowed
};

/// The scheme a mesh is subdivided by: the request's, else its extras'
/// {"octex": {"subdivision": NAME}}, else none.
Result<std::optional<SubdivisionScheme>> subdivisionOf(const tinygltf::Mesh& mesh, int index,
                                                       const SubdivisionRequest& request) {
    if (request.scheme) return std::optional<SubdivisionScheme>(request.scheme);
    if (!mesh.extras.IsObject() || !mesh.extras.Has("octex")) return std::optional<SubdivisionScheme>();
    const tinygltf::Value& octex = mesh.extras.Get("octex");
    if (!octex.IsObject() || !octex.Has("subdivision")) return std::optional<SubdivisionScheme>();
    const tinygltf::Value& name = octex.Get("subdivision");
    const std::optional<SubdivisionScheme> scheme =
        name.IsString() ? parseSubdivisionScheme(name.Get<std::string>()) : std::nullopt;
    if (!scheme)
        return invalidData("meshes[" + std::to_string(index) +
                           "].extras.octex.subdivision: not \"catmull-clark\" or \"loop\"");
    return scheme;
}

/// World matrices from local ones down the hierarchy; InvalidData on a cycle.
Result<std::vector<Mat4>> worldMatrices(const std::vector<int>& parent, const std::vector<Mat4>& local) {
    const size_t nodeCount = parent.size();
    std::vector<Mat4> world(nodeCount);
    std::vector<char> done(nodeCount, 0);
    for (size_t i = 0; i < nodeCount; ++i) {
        std::vector<size_t> chain;
        size_t k = i;
        while (!done[k]) {
            chain.push_back(k);
            if (chain.size() > nodeCount)
                return invalidData("node " + std::to_string(i) + ": the hierarchy has a cycle");
            if (parent[k] < 0) break;
            k = static_cast<size_t>(parent[k]);
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            world[*it] = parent[*it] < 0 ? local[*it] : mul(world[static_cast<size_t>(parent[*it])], local[*it]);
            done[*it] = 1;
        }
    }
    return world;
}

Vec3 unit(const Vec3& v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return len > 0 && std::isfinite(len) ? Vec3{{v[0] / len, v[1] / len, v[2] / len}} : v;
}

/// The camera node `ni` references, placed by its world matrix.
Result<GltfCamera> camera(const tinygltf::Model& model, int ni, const std::vector<Mat4>& world) {
    const tinygltf::Node& node = model.nodes[static_cast<size_t>(ni)];
    if (static_cast<size_t>(node.camera) >= model.cameras.size())
        return invalidData("node " + std::to_string(ni) + ": camera " + std::to_string(node.camera) +
                           " does not exist");
    const tinygltf::Camera& c = model.cameras[static_cast<size_t>(node.camera)];
    GltfCamera out;
    out.name = c.name.empty() ? node.name : c.name;
    out.index = node.camera;
    out.node = ni;
    out.perspective = c.type != "orthographic";
    if (out.perspective) {
        out.yfov = c.perspective.yfov;
        out.aspectRatio = c.perspective.aspectRatio;
        out.znear = c.perspective.znear;
        out.zfar = c.perspective.zfar;
    } else {
        out.xmag = c.orthographic.xmag;
        out.ymag = c.orthographic.ymag;
        out.znear = c.orthographic.znear;
        out.zfar = c.orthographic.zfar;
    }
    const Mat4& m = world[static_cast<size_t>(ni)];
    out.position = transformPoint(m, {{0.0, 0.0, 0.0}});
    out.forward = unit(transformDirection(m, {{0.0, 0.0, -1.0}}));
    Vec3 up = transformDirection(m, {{0.0, 1.0, 0.0}});
    const double d = up[0] * out.forward[0] + up[1] * out.forward[1] + up[2] * out.forward[2];
    for (size_t k = 0; k < 3; ++k) up[k] -= d * out.forward[k];
    out.up = unit(up);
    return out;
}

/// The files of `model` for GltfScene::files: the model, every file read,
/// every image file named (read or not), each once.
std::vector<std::string> filesOf(const std::string& path, const tinygltf::Model& model, const ModelFileAccess& access) {
    std::vector<std::string> files{path};
    auto add = [&](const std::string& f) {
        if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
    };
    for (const std::string& f : access.read) add(f);
    for (const tinygltf::Image& image : model.images)
        if (!image.uri.empty()) add(resolveReference(access.baseDir, percentDecode(image.uri)));
    return files;
}

Result<GltfScene> load(const std::string& path, const GltfLoadOptions& options) {
    ModelFileAccess access;
    tinygltf::Model model;
    OCTEX_RETURN_IF_ERROR(loadTinyGltfModel(path, options.allowOutsidePaths, access, model));
    const std::string& baseDir = access.baseDir;

    GltfScene scene;
    scene.path = path;
    scene.allowOutsidePaths = options.allowOutsidePaths;
    scene.files = filesOf(path, model, access);
    for (size_t i = 0; i < model.materials.size(); ++i) {
        OCTEX_ASSIGN_OR_RETURN(GltfMaterial m, material(model, baseDir, i));
        scene.materials.push_back(std::move(m));
    }

    // World matrices of every node (joints may sit outside the scene).
    const size_t nodeCount = model.nodes.size();
    std::vector<int> parent(nodeCount, -1);
    for (size_t i = 0; i < nodeCount; ++i)
        for (int c : model.nodes[i].children) {
            if (c < 0 || static_cast<size_t>(c) >= nodeCount)
                return invalidData("node " + std::to_string(i) + ": child " + std::to_string(c) + " does not exist");
            if (parent[static_cast<size_t>(c)] >= 0)
                return invalidData("node " + std::to_string(c) + " has two parents");
            parent[static_cast<size_t>(c)] = static_cast<int>(i);
        }
    std::vector<Mat4> local(nodeCount);
    for (size_t i = 0; i < nodeCount; ++i) local[i] = restLocalMatrix(model.nodes[i]);
    OCTEX_ASSIGN_OR_RETURN(std::vector<Mat4> world, worldMatrices(parent, local));
    std::vector<Mat4> posedWorld;
    if (options.poseSeconds) {
        OCTEX_ASSIGN_OR_RETURN(AnimatedLocals posed, animatedLocalMatrices(model, *options.poseSeconds));
        OCTEX_ASSIGN_OR_RETURN(posedWorld, worldMatrices(parent, posed.local));
        scene.animationSeconds = posed.animationSeconds;
        scene.poseClamped = posed.clamped;
    }

    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const size_t s = (model.defaultScene >= 0 && static_cast<size_t>(model.defaultScene) < model.scenes.size())
                             ? static_cast<size_t>(model.defaultScene)
                             : 0;
        roots = model.scenes[s].nodes;
    } else {
        for (size_t i = 0; i < nodeCount; ++i)
            if (parent[i] < 0) roots.push_back(static_cast<int>(i));
    }

    Loader l(model, world, posedWorld, scene);
    std::vector<int> cameraNodes;
    std::vector<int> stack(roots.rbegin(), roots.rend());
    std::vector<char> visited(nodeCount, 0);
    while (!stack.empty()) {
        const int ni = stack.back();
        stack.pop_back();
        if (ni < 0 || static_cast<size_t>(ni) >= nodeCount)
            return invalidData("scene node " + std::to_string(ni) + " does not exist");
        if (visited[static_cast<size_t>(ni)]) continue;
        visited[static_cast<size_t>(ni)] = 1;
        const tinygltf::Node& node = model.nodes[static_cast<size_t>(ni)];
        if (node.camera >= 0) cameraNodes.push_back(ni);
        if (node.mesh >= 0) {
            if (static_cast<size_t>(node.mesh) >= model.meshes.size())
                return invalidData("node " + std::to_string(ni) + ": mesh " + std::to_string(node.mesh) +
                                   " does not exist");
            const size_t pc = model.meshes[static_cast<size_t>(node.mesh)].primitives.size();
            for (size_t p = 0; p < pc; ++p) OCTEX_RETURN_IF_ERROR(l.primitive(ni, node.mesh, static_cast<int>(p)));
        }
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    }
    if (scene.triangleCount() == 0) return invalidData("no triangles");
    for (GltfPrimitive& p : scene.primitives) {
        OCTEX_ASSIGN_OR_RETURN(const std::optional<SubdivisionScheme> scheme,
                               subdivisionOf(model.meshes[size_t(p.meshIndex)], p.meshIndex, options.subdivision));
        if (!scheme) continue;
        SubdivisionOptions subdivision;
        subdivision.scheme = *scheme;
        subdivision.level = options.subdivision.level;
        subdivision.limit = options.subdivision.limit;
        const GltfMaterial* material = p.material >= 0 ? &scene.materials[size_t(p.material)] : nullptr;
        OCTEX_RETURN_IF_ERROR(scene_detail::subdividePrimitive(p, scene_detail::cageOfTriangles(p), subdivision,
                                                               material));
        ++scene.subdividedPrimitives;
    }
    scene.subdivision = options.subdivision;
    scene_detail::finishScene(scene);
    for (int ni : cameraNodes) {
        OCTEX_ASSIGN_OR_RETURN(GltfCamera cam, camera(model, ni, posedWorld.empty() ? world : posedWorld));
        scene.cameras.push_back(std::move(cam));
    }
    return scene;
}

}  // namespace

Result<GltfScene> loadGltfScene(const std::string& path) { return loadGltfScene(path, GltfLoadOptions{}); }

Result<GltfScene> loadGltfScene(const std::string& path, const GltfLoadOptions& options) {
    Result<GltfScene> r = load(path, options);
    if (!r.isOk()) return r.status().withContext(path);
    return r;
}

}  // namespace octex
