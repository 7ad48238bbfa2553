// makeUvShader: OpenImageIO TextureSystem look-ups at interpolated UVs.
#include "octex/uv_shader.h"

#include <OpenImageIO/texture.h>

#include <cmath>
#include <filesystem>

#include "octex/channels.h"

namespace octex {

namespace {

OIIO::TextureOpt::Wrap wrapOf(int gltf) {
    switch (gltf) {
        case kGltfWrapClampToEdge: return OIIO::TextureOpt::WrapClamp;
        case kGltfWrapMirroredRepeat: return OIIO::TextureOpt::WrapMirror;
        default: return OIIO::TextureOpt::WrapPeriodic;
    }
}

// What one primitive reads.
struct PrimitiveMap {
    OIIO::TextureSystem::TextureHandle* handle = nullptr;  // nullptr: the factor alone
    const GltfTextureRef* ref = nullptr;
    const std::vector<std::array<float, 2>>* uvs = nullptr;
    std::array<float, 3> factor{{1.0f, 1.0f, 1.0f}};
    bool srgb = true;
};

class UvShader;

class UvShadingContext final : public ShadingContext {
public:
    UvShadingContext(const UvShader& shader);
    ~UvShadingContext() override;
    Result<bool> shade(const SurfaceHit& hit, float* rgb) override;

private:
    const UvShader& m_shader;
    OIIO::TextureSystem::Perthread* m_thread;
};

class UvShader final : public SurfaceShader {
public:
    UvShader(const GltfScene& scene, OIIO::TextureSystem* ts) : m_scene(scene), m_ts(ts) {}
    ~UvShader() override { OIIO::TextureSystem::destroy(m_ts); }
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<UvShadingContext>(*this); }

    const GltfScene& m_scene;
    OIIO::TextureSystem* m_ts;
    std::vector<PrimitiveMap> m_maps;
};

UvShadingContext::UvShadingContext(const UvShader& shader)
    : m_shader(shader), m_thread(shader.m_ts->create_thread_info()) {}
UvShadingContext::~UvShadingContext() { m_shader.m_ts->destroy_thread_info(m_thread); }

Result<bool> UvShadingContext::shade(const SurfaceHit& hit, float* rgb) {
    const PrimitiveMap& map = m_shader.m_maps[hit.mesh];
    if (!map.handle) {
        for (int c = 0; c < 3; ++c) rgb[c] = map.factor[size_t(c)];
        return true;
    }
    const std::array<uint32_t, 3>& tri = m_shader.m_scene.primitives[hit.mesh].mesh.triangles[hit.triangle];
    const double w0 = 1.0 - double(hit.u) - double(hit.v);
    std::array<double, 2> uv;
    for (int a = 0; a < 2; ++a)
        uv[size_t(a)] = w0 * (*map.uvs)[tri[0]][size_t(a)] + double(hit.u) * (*map.uvs)[tri[1]][size_t(a)] +
                        double(hit.v) * (*map.uvs)[tri[2]][size_t(a)];
    if (map.ref->transform) uv = map.ref->transform->apply(uv);
    OIIO::TextureOpt opt;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    opt.swrap = wrapOf(map.ref->wrapS);
    opt.twrap = wrapOf(map.ref->wrapT);
    float texel[3];
    // OpenImageIO's (s, t) = (0, 0) is the image's top-left corner, as glTF's (u, v).
    if (!m_shader.m_ts->texture(map.handle, m_thread, opt, float(uv[0]), float(uv[1]), 0, 0, 0, 0, 3, texel))
        return ioError(map.ref->imagePath + ": " + m_shader.m_ts->geterror());
    for (int c = 0; c < 3; ++c)
        rgb[c] = (map.srgb ? srgbToLinear(std::clamp(texel[c], 0.0f, 1.0f)) : texel[c]) * map.factor[size_t(c)];
    return true;
}

}  // namespace

Result<std::unique_ptr<SurfaceShader>> makeUvShader(const GltfScene& scene, GltfMapRole role) {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 2048.0f);
    auto shader = std::make_unique<UvShader>(scene, ts);
    OIIO::TextureSystem::Perthread* thread = ts->get_perthread_info();
    for (const GltfPrimitive& prim : scene.primitives) {
        PrimitiveMap map;
        const GltfMaterial* material =
                prim.material >= 0 && size_t(prim.material) < scene.materials.size() ? &scene.materials[size_t(prim.material)] : nullptr;
        if (material && role == GltfMapRole::BaseColor)
            for (int c = 0; c < 3; ++c) map.factor[size_t(c)] = float(material->baseColorFactor[size_t(c)]);
        if (material && role == GltfMapRole::Emissive)
            for (int c = 0; c < 3; ++c) map.factor[size_t(c)] = float(material->emissiveFactor[size_t(c)]);
        map.srgb = role == GltfMapRole::BaseColor || role == GltfMapRole::Emissive;
        const GltfTextureRef* ref = material ? material->map(role) : nullptr;
        if (ref && size_t(ref->uvSet()) < prim.uvSets.size()) {
            if (ref->imagePath.empty())
                return unsupported("image " + std::to_string(ref->image) +
                                   " is embedded in the file; --uv reads map files only");
            if (!std::filesystem::exists(ref->imagePath))
                return ioError(ref->imagePath + ": map not found");
            map.handle = ts->get_texture_handle(OIIO::ustring(ref->imagePath), thread);
            if (!map.handle) return ioError(ref->imagePath + ": " + ts->geterror());
            map.ref = ref;
            map.uvs = &prim.uvSets[size_t(ref->uvSet())];
        }
        shader->m_maps.push_back(map);
    }
    return std::unique_ptr<SurfaceShader>(std::move(shader));
}

}  // namespace octex
