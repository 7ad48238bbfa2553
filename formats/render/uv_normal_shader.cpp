// makeUvNormalShader: shading normals from each primitive's tangent-space normal map (uv_maps.h).
#include "octex/normal_map.h"
#include "octex/uv_shader.h"
#include "octex/vec3.h"
#include "uv_maps.h"

namespace octex {

namespace {

class UvNormalShader;

class UvNormalContext final : public NormalContext {
public:
    explicit UvNormalContext(const detail::UvMaps& maps) : m_maps(maps), m_reader(maps) {}
    Result<bool> normal(const SurfaceHit& hit, std::array<double, 3>& restNormal) override;

private:
    const detail::UvMaps& m_maps;
    detail::UvMaps::Reader m_reader;
};

class UvNormalShader final : public NormalShader {
public:
    explicit UvNormalShader(std::unique_ptr<detail::UvMaps> maps) : m_maps(std::move(maps)) {}
    std::unique_ptr<NormalContext> newContext() const override { return std::make_unique<UvNormalContext>(*m_maps); }

private:
    std::unique_ptr<detail::UvMaps> m_maps;
};

Result<bool> UvNormalContext::normal(const SurfaceHit& hit, std::array<double, 3>& restNormal) {
    const GltfPrimitive& prim = m_maps.scene().primitives[hit.mesh];
    const TriangleMesh& mesh = prim.mesh;
    if (!m_maps.has(hit.mesh) || prim.tangents.size() != mesh.positions.size()) return false;
    float texel[3];
    OCTEX_RETURN_IF_ERROR(m_reader.texel(hit, /*srgb=*/false, texel));
    const std::array<uint32_t, 3>& tri = mesh.triangles[hit.triangle];
    const double w[3] = {1.0 - double(hit.u) - double(hit.v), double(hit.u), double(hit.v)};
    Vec3d normal{0.0, 0.0, 0.0};
    std::array<double, 4> tangent{{0.0, 0.0, 0.0, 0.0}};
    int handedness = 0;
    for (size_t k = 0; k < 3; ++k) {
        if (mesh.normals.size() == mesh.positions.size())
            for (size_t a = 0; a < 3; ++a) normal[a] += w[k] * double(mesh.normals[tri[k]][a]);
        for (size_t a = 0; a < 3; ++a) tangent[a] += w[k] * double(prim.tangents[tri[k]][a]);
        handedness += prim.tangents[tri[k]][3] < 0.0f ? -1 : 1;
    }
    tangent[3] = handedness < 0 ? -1.0 : 1.0;  // the majority of the corners': three votes, never a tie
    if (mesh.normals.size() != mesh.positions.size()) {
        const Vec3d p0 = toDouble(mesh.positions[tri[0]]);
        normal = cross(sub(toDouble(mesh.positions[tri[1]]), p0), sub(toDouble(mesh.positions[tri[2]]), p0));
    }
    const GltfMaterial* material = m_maps.material(hit.mesh);
    restNormal = tangentToTextureNormal(texel, material ? material->normalScale : 1.0, normal, tangent);
    return true;
}

}  // namespace

Result<std::unique_ptr<NormalShader>> makeUvNormalShader(const GltfScene& scene) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<detail::UvMaps> maps, detail::UvMaps::open(scene, GltfMapRole::Normal));
    return std::unique_ptr<NormalShader>(std::make_unique<UvNormalShader>(std::move(maps)));
}

}  // namespace octex
