// makeUvShader: OpenImageIO TextureSystem look-ups at interpolated UVs.
#include "octex/uv_shader.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "../image/encoded_image.h"
#include "octex/channels.h"
#include "octex/image_io.h"

namespace octex {

namespace {

OIIO::TextureOpt::Wrap wrapOf(int gltf) {
    switch (gltf) {
        case kGltfWrapClampToEdge: return OIIO::TextureOpt::WrapClamp;
        case kGltfWrapMirroredRepeat: return OIIO::TextureOpt::WrapMirror;
        default: return OIIO::TextureOpt::WrapPeriodic;
    }
}

// OIIO's messages may run over several lines: the first.
std::string firstLine(std::string message) {
    if (const size_t nl = message.find('\n'); nl != std::string::npos) message.resize(nl);
    while (!message.empty() && (message.back() == ' ' || message.back() == '\r')) message.pop_back();
    return message.empty() ? "unknown error" : message;
}

// What one primitive reads.
struct PrimitiveMap {
    OIIO::TextureSystem::TextureHandle* handle = nullptr;  // nullptr: the factor alone
    const GltfTextureRef* ref = nullptr;
    std::string name;  // the map file, or "MODEL: image N (embedded)", for messages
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
    ~UvShader() override { OIIO::TextureSystem::destroy(m_ts); }  // before the readers of embedded maps
    std::unique_ptr<ShadingContext> newContext() const override { return std::make_unique<UvShadingContext>(*this); }

    /// The map `ref` names, checked to decode (checkTextureMap: refused as
    /// uv2oct refuses it), then handed to the TextureSystem: a file by its
    /// path, an embedded map as an in-memory file the ImageCache reads
    /// through an IOProxy over the scene's bytes.
    Result<OIIO::TextureSystem::TextureHandle*> openMap(const GltfTextureRef& ref, const std::string& name) {
        OIIO::TextureSystem::Perthread* thread = m_ts->get_perthread_info();
        OIIO::ustring file;
        if (!ref.imagePath.empty()) {
            if (!std::filesystem::exists(ref.imagePath)) return invalidData(name + ": map not found");
            OCTEX_RETURN_IF_ERROR(checkTextureMap(ref.imagePath));
            file = OIIO::ustring(ref.imagePath);
        } else {
            OCTEX_RETURN_IF_ERROR(checkTextureMap(ref.encodedBytes, name, ref.mimeType));
            // The ImageCache picks the reader by the name's extension; the name
            // is only a key in this shader's own cache.
            file = OIIO::ustring("embedded image " + std::to_string(ref.image) +
                                 detail::encodedImageExtension(ref.encodedBytes.data(), ref.encodedBytes.size(),
                                                               ref.mimeType));
            m_embedded.push_back(std::make_unique<OIIO::Filesystem::IOMemReader>(ref.encodedBytes.data(),
                                                                                 ref.encodedBytes.size()));
            OIIO::Filesystem::IOProxy* proxy = m_embedded.back().get();
            OIIO::ImageSpec config;
            config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
            if (!m_ts->imagecache()->add_file(file, nullptr, &config))
                return invalidData(name + ": " + firstLine(m_ts->imagecache()->geterror()));
        }
        OIIO::TextureSystem::TextureHandle* handle = m_ts->get_texture_handle(file, thread);
        if (!handle || !m_ts->good(handle)) return invalidData(name + ": " + firstLine(m_ts->geterror()));
        return handle;
    }

    const GltfScene& m_scene;
    OIIO::TextureSystem* m_ts;
    std::vector<PrimitiveMap> m_maps;
    std::vector<std::unique_ptr<OIIO::Filesystem::IOMemReader>> m_embedded;  // what embedded maps read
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
        return invalidData(map.name + ": " + firstLine(m_shader.m_ts->geterror()));
    for (int c = 0; c < 3; ++c)
        rgb[c] = (map.srgb ? srgbToLinear(std::clamp(texel[c], 0.0f, 1.0f)) : texel[c]) * map.factor[size_t(c)];
    return true;
}

}  // namespace

Result<std::unique_ptr<SurfaceShader>> makeUvShader(const GltfScene& scene, GltfMapRole role) {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 2048.0f);
    // glTF's colours are straight (unassociated) alpha, as a PNG stores them and
    // uv2oct reads them: without this the TextureSystem premultiplies them on
    // read, and a map with alpha would render darker than its colours.
    ts->attribute("unassociatedalpha", 1);
    auto shader = std::make_unique<UvShader>(scene, ts);
    struct OpenedMap {
        OIIO::TextureSystem::TextureHandle* handle;
        std::string name;
    };
    std::map<int, OpenedMap> opened;  // by glTF image: each map checked and opened once
    for (const GltfPrimitive& prim : scene.primitives) {
        PrimitiveMap map;
        const GltfMaterial* material = prim.material >= 0 && size_t(prim.material) < scene.materials.size()
                                           ? &scene.materials[size_t(prim.material)]
                                           : nullptr;
        if (material && role == GltfMapRole::BaseColor)
            for (int c = 0; c < 3; ++c) map.factor[size_t(c)] = float(material->baseColorFactor[size_t(c)]);
        if (material && role == GltfMapRole::Emissive)
            for (int c = 0; c < 3; ++c) map.factor[size_t(c)] = float(material->emissiveFactor[size_t(c)]);
        map.srgb = role == GltfMapRole::BaseColor || role == GltfMapRole::Emissive;
        const GltfTextureRef* ref = material ? material->map(role) : nullptr;
        if (ref && size_t(ref->uvSet()) < prim.uvSets.size()) {
            auto found = opened.find(ref->image);
            if (found == opened.end()) {
                const std::string name = ref->imagePath.empty()
                                             ? scene.path + ": image " + std::to_string(ref->image) + " (embedded)"
                                             : ref->imagePath;
                OCTEX_ASSIGN_OR_RETURN(OIIO::TextureSystem::TextureHandle * handle, shader->openMap(*ref, name));
                found = opened.emplace(ref->image, OpenedMap{handle, name}).first;
            }
            map.handle = found->second.handle;
            map.name = found->second.name;
            map.ref = ref;
            map.uvs = &prim.uvSets[size_t(ref->uvSet())];
        }
        shader->m_maps.push_back(map);
    }
    return std::unique_ptr<SurfaceShader>(std::move(shader));
}

}  // namespace octex
