// makeUvShader: the colour of a role's maps at interpolated UVs (uv_maps.h).
#include "octex/uv_shader.h"

#include "uv_maps.h"

namespace octex {

namespace {

class UvShader;

class UvShadingContext final : public ShadingContext {
public:
    explicit UvShadingContext(const UvShader& shader);
    Result<bool> shade(const SurfaceHit& hit, float* rgb) override;

private:
    const UvShader& m_shader;
    detail::UvMaps::Reader m_reader;
};

class UvShader final : public SurfaceShader {
public:
    UvShader(std::unique_ptr<detail::UvMaps> maps, GltfMapRole role) : m_maps(std::move(maps)) {
        m_srgb = role == GltfMapRole::BaseColor || role == GltfMapRole::Emissive;
        for (uint32_t p = 0; p < m_maps->scene().primitives.size(); ++p) {
            std::array<float, 3> factor{{1.0f, 1.0f, 1.0f}};
            const GltfMaterial* material = m_maps->material(p);
            if (material && role == GltfMapRole::BaseColor)
                for (int c = 0; c < 3; ++c) factor[size_t(c)] = float(material->baseColorFactor[size_t(c)]);
            if (material && role == GltfMapRole::Emissive)
                for (int c = 0; c < 3; ++c) factor[size_t(c)] = float(material->emissiveFactor[size_t(c)]);
            m_factors.push_back(factor);
        }
    }
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<UvShadingContext>(*this); }

    std::unique_ptr<detail::UvMaps> m_maps;
    std::vector<std::array<float, 3>> m_factors;  // by primitive
    bool m_srgb = true;
};

UvShadingContext::UvShadingContext(const UvShader& shader) : m_shader(shader), m_reader(*shader.m_maps) {}

Result<bool> UvShadingContext::shade(const SurfaceHit& hit, float* rgb) {
    const std::array<float, 3>& factor = m_shader.m_factors[hit.mesh];
    if (!m_shader.m_maps->has(hit.mesh)) {
        for (int c = 0; c < 3; ++c) rgb[c] = factor[size_t(c)];
        return true;
    }
    float texel[3];
    OCTEX_RETURN_IF_ERROR(m_reader.texel(hit, m_shader.m_srgb, texel));
    for (int c = 0; c < 3; ++c) rgb[c] = texel[c] * factor[size_t(c)];
    return true;
}

}  // namespace

Result<std::unique_ptr<SurfaceShader>> makeUvShader(const GltfScene& scene, GltfMapRole role) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<detail::UvMaps> maps, detail::UvMaps::open(scene, role));
    return std::unique_ptr<SurfaceShader>(std::make_unique<UvShader>(std::move(maps), role));
}

}  // namespace octex
