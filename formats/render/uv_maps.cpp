// UvMaps: a role's maps opened in a TextureSystem, looked up at interpolated UVs.
#include "uv_maps.h"

#include <OpenImageIO/imagecache.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "../image/encoded_image.h"
#include "octex/channels.h"
#include "octex/image_io.h"

namespace octex::detail {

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

}  // namespace

// Before the readers of embedded maps. teardown_imagecache: OpenImageIO 2.4
// frees the ImageCache a non-shared TextureSystem made for itself only then
// (its header says the flag matters only for the shared one); without it
// each UvMaps leaked its cache.
UvMaps::~UvMaps() { OIIO::TextureSystem::destroy(m_ts, /*teardown_imagecache=*/true); }

const GltfMaterial* UvMaps::material(uint32_t mesh) const {
    const int m = m_scene.primitives[mesh].material;
    return m >= 0 && size_t(m) < m_scene.materials.size() ? &m_scene.materials[size_t(m)] : nullptr;
}

// The map `ref` names, checked to decode (checkTextureMap: refused as uv2oct
// refuses it), then handed to the TextureSystem: a file by its path, an
// embedded map as an in-memory file the ImageCache reads through an IOProxy
// over the scene's bytes.
Result<OIIO::TextureSystem::TextureHandle*> UvMaps::openMap(const GltfTextureRef& ref, const std::string& name) {
    OIIO::TextureSystem::Perthread* thread = m_ts->get_perthread_info();
    OIIO::ustring file;
    if (!ref.imagePath.empty()) {
        if (!std::filesystem::exists(ref.imagePath)) return invalidData(name + ": map not found");
        OCTEX_RETURN_IF_ERROR(checkTextureMap(ref.imagePath));
        file = OIIO::ustring(ref.imagePath);
    } else {
        OCTEX_RETURN_IF_ERROR(checkTextureMap(ref.encodedBytes, name, ref.mimeType));
        // The ImageCache picks the reader by the name's extension; the name
        // is only a key in this TextureSystem's own cache.
        file = OIIO::ustring("embedded image " + std::to_string(ref.image) +
                             encodedImageExtension(ref.encodedBytes.data(), ref.encodedBytes.size(), ref.mimeType));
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

Result<std::unique_ptr<UvMaps>> UvMaps::open(const GltfScene& scene, GltfMapRole role) {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("max_memory_MB", 2048.0f);
    // glTF's colours are straight (unassociated) alpha, as a PNG stores them and
    // uv2oct reads them: without this the TextureSystem premultiplies them on
    // read, and a map with alpha would render darker than its colours.
    ts->attribute("unassociatedalpha", 1);
    std::unique_ptr<UvMaps> maps(new UvMaps(scene, ts));
    struct OpenedMap {
        OIIO::TextureSystem::TextureHandle* handle;
        std::string name;
        int width, height;
    };
    std::map<int, OpenedMap> opened;  // by glTF image: each map checked and opened once
    for (uint32_t p = 0; p < scene.primitives.size(); ++p) {
        const GltfPrimitive& prim = scene.primitives[p];
        PrimitiveMap map;
        const GltfMaterial* material = maps->material(p);
        const GltfTextureRef* ref = material ? material->map(role) : nullptr;
        if (ref && size_t(ref->uvSet()) < prim.uvSets.size()) {
            auto found = opened.find(ref->image);
            if (found == opened.end()) {
                const std::string name = ref->imagePath.empty()
                                             ? scene.path + ": image " + std::to_string(ref->image) + " (embedded)"
                                             : ref->imagePath;
                OCTEX_ASSIGN_OR_RETURN(OIIO::TextureSystem::TextureHandle * handle, maps->openMap(*ref, name));
                int resolution[2] = {0, 0};
                if (!ts->get_texture_info(handle, nullptr, 0, OIIO::ustring("resolution"),
                                          OIIO::TypeDesc(OIIO::TypeDesc::INT, 2), resolution) ||
                    resolution[0] < 1 || resolution[1] < 1)
                    return invalidData(name + ": " + firstLine(ts->geterror()));
                found = opened.emplace(ref->image, OpenedMap{handle, name, resolution[0], resolution[1]}).first;
            }
            map.handle = found->second.handle;
            map.width = found->second.width;
            map.height = found->second.height;
            map.name = found->second.name;
            map.ref = ref;
            map.uvs = &prim.uvSets[size_t(ref->uvSet())];
        }
        maps->m_maps.push_back(map);
    }
    return maps;
}

UvMaps::Reader::Reader(const UvMaps& maps) : m_maps(maps), m_thread(maps.m_ts->create_thread_info()) {}
UvMaps::Reader::~Reader() { m_maps.m_ts->destroy_thread_info(m_thread); }

Status UvMaps::Reader::texel(const SurfaceHit& hit, bool srgb, float* rgb) {
    const PrimitiveMap& map = m_maps.m_maps[hit.mesh];
    const std::array<uint32_t, 3>& tri = m_maps.m_scene.primitives[hit.mesh].mesh.triangles[hit.triangle];
    const double w0 = 1.0 - double(hit.u) - double(hit.v);
    std::array<double, 2> uv;
    for (int a = 0; a < 2; ++a)
        uv[size_t(a)] = w0 * (*map.uvs)[tri[0]][size_t(a)] + double(hit.u) * (*map.uvs)[tri[1]][size_t(a)] +
                        double(hit.v) * (*map.uvs)[tri[2]][size_t(a)];
    if (map.ref->transform) uv = map.ref->transform->apply(uv);
    OIIO::TextureOpt opt;
    opt.interpmode = OIIO::TextureOpt::InterpClosest;
    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    opt.swrap = wrapOf(map.ref->wrapS);
    opt.twrap = wrapOf(map.ref->wrapT);
    // The four texels around the UV (texel centres at ((x + 0.5) / width, (y + 0.5) / height)), each
    // read at its centre; OpenImageIO's (s, t) = (0, 0) is the image's top-left corner, as glTF's (u, v).
    const double x = uv[0] * double(map.width) - 0.5, y = uv[1] * double(map.height) - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    double sum[3] = {0.0, 0.0, 0.0};
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            const double weight = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
            const float s = float((x0 + double(dx) + 0.5) / double(map.width));
            const float t = float((y0 + double(dy) + 0.5) / double(map.height));
            float texel[3];
            if (!m_maps.m_ts->texture(map.handle, m_thread, opt, s, t, 0, 0, 0, 0, 3, texel))
                return invalidData(map.name + ": " + firstLine(m_maps.m_ts->geterror()));
            for (int c = 0; c < 3; ++c)
                sum[c] += weight * double(srgb ? srgbToLinear(std::clamp(texel[c], 0.0f, 1.0f)) : texel[c]);
        }
    for (int c = 0; c < 3; ++c) rgb[c] = float(sum[c]);
    return Status::ok();
}

}  // namespace octex::detail
