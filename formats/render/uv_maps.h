// One material role's 2D maps of a glTF scene, looked up at render hits
// through OpenImageIO's TextureSystem. Private to formats: the colour and the
// normal shaders of `oct-render --uv` (uv_shader.h) both read through it.
#pragma once

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/texture.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/render.h"
#include "octex/status.h"

namespace octex::detail {

/// Every primitive's map of one role, opened once per glTF image: bilinear,
/// no MIP mapping (as the octree's point look-up), the sampler's wrap modes
/// and KHR_texture_transform. The scene must outlive it (embedded maps are
/// read from their GltfTextureRef::encodedBytes).
class UvMaps {
public:
    /// Opens the maps of `role`, each checked to decode first
    /// (checkTextureMap), with the errors makeUvShader() documents. A
    /// primitive whose material has no such map, or whose mesh lacks the
    /// map's UV set, has none.
    static Result<std::unique_ptr<UvMaps>> open(const GltfScene& scene, GltfMapRole role);
    ~UvMaps();
    UvMaps(const UvMaps&) = delete;
    UvMaps& operator=(const UvMaps&) = delete;

    const GltfScene& scene() const { return m_scene; }
    /// The material of render mesh (primitive) `mesh`, or nullptr.
    const GltfMaterial* material(uint32_t mesh) const;
    /// Whether primitive `mesh` has a map of the role.
    bool has(uint32_t mesh) const { return m_maps[mesh].handle != nullptr; }

    /// One thread's look-ups (a shading context holds one).
    class Reader {
    public:
        explicit Reader(const UvMaps& maps);
        ~Reader();
        Reader(const Reader&) = delete;
        Reader& operator=(const Reader&) = delete;
        /// The first three channels of the hit primitive's map at the hit's
        /// interpolated (and transformed) UV, bilinear in linear light: the
        /// four texels around it read as stored (OpenImageIO's closest texel,
        /// through the sampler's wrap modes), scaled to [0,1], decoded from
        /// sRGB when `srgb`, then blended. So an sRGB map is filtered as a GPU
        /// filters an sRGB texture and as uv2oct reads its maps
        /// (TextureMap::sampleBilinear); OpenImageIO's own bilinear would
        /// blend the encoded values, brighter or darker than linear light at
        /// every edge between texels. Requires has(hit.mesh). InvalidData
        /// naming the map when OpenImageIO fails.
        Status texel(const SurfaceHit& hit, bool srgb, float* rgb);

    private:
        const UvMaps& m_maps;
        OIIO::TextureSystem::Perthread* m_thread;
    };

private:
    struct PrimitiveMap {
        OIIO::TextureSystem::TextureHandle* handle = nullptr;  // nullptr: no map
        const GltfTextureRef* ref = nullptr;
        std::string name;  // the map file, or "MODEL: image N (embedded)", for messages
        int width = 0, height = 0;
        const std::vector<std::array<float, 2>>* uvs = nullptr;
    };

    UvMaps(const GltfScene& scene, OIIO::TextureSystem* ts) : m_scene(scene), m_ts(ts) {}
    Result<OIIO::TextureSystem::TextureHandle*> openMap(const GltfTextureRef& ref, const std::string& name);

    const GltfScene& m_scene;
    OIIO::TextureSystem* m_ts;
    std::vector<PrimitiveMap> m_maps;                                        // by primitive
    std::vector<std::unique_ptr<OIIO::Filesystem::IOMemReader>> m_embedded;  // what embedded maps read
};

}  // namespace octex::detail
