// makeOctreeShader and makeOctreeNormalShader: a hit's colour, or its shading
// normal, from an octree texture's Smooth look-up at its rest position.
#include <cmath>

#include "octex/normal_map.h"
#include "octex/render.h"

namespace octex {

namespace {

// The Smooth look-up at the hit's rest position: the point's, or over its footprint.
Status lookUp(Sampler& sampler, OctreeShaderFilter filter, const SurfaceHit& hit, float* v) {
    if (filter == OctreeShaderFilter::Mip) return sampler.sample(hit.rest, hit.footprint, Filter::Smooth, v);
    return sampler.sample(hit.rest, Filter::Smooth, v);
}

class OctreeShadingContext final : public ShadingContext {
public:
    OctreeShadingContext(const TextureAccess& texture, OctreeShaderFilter filter)
        : m_sampler(texture), m_channels(texture.info().layout.channels), m_filter(filter) {}
    Result<bool> shade(const SurfaceHit& hit, float* rgb) override {
        float v[4];
        OCTEX_RETURN_IF_ERROR(lookUp(m_sampler, m_filter, hit, v));
        if (std::isnan(v[0])) return false;
        if (m_channels >= 3) {
            for (int c = 0; c < 3; ++c) rgb[c] = v[c];
        } else {
            rgb[0] = rgb[1] = rgb[2] = v[0];
        }
        return true;
    }

private:
    Sampler m_sampler;
    int m_channels;
    OctreeShaderFilter m_filter;
};

class OctreeShader final : public SurfaceShader {
public:
    OctreeShader(const TextureAccess& texture, OctreeShaderFilter filter) : m_texture(texture), m_filter(filter) {}
    std::unique_ptr<ShadingContext> newContext() const override {
        return std::make_unique<OctreeShadingContext>(m_texture, m_filter);
    }

private:
    const TextureAccess& m_texture;
    OctreeShaderFilter m_filter;
};

class OctreeNormalContext final : public NormalContext {
public:
    OctreeNormalContext(const TextureAccess& texture, OctreeShaderFilter filter)
        : m_sampler(texture), m_filter(filter) {}
    Result<bool> normal(const SurfaceHit& hit, std::array<double, 3>& restNormal) override {
        float v[4];
        OCTEX_RETURN_IF_ERROR(lookUp(m_sampler, m_filter, hit, v));
        const std::array<float, 3> n = unbiasNormal(v);  // NaN (no colour) comes back as zero
        if (n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f) return false;
        restNormal = {n[0], n[1], n[2]};
        return true;
    }

private:
    Sampler m_sampler;
    OctreeShaderFilter m_filter;
};

class OctreeNormalShader final : public NormalShader {
public:
    OctreeNormalShader(const TextureAccess& texture, OctreeShaderFilter filter)
        : m_texture(texture), m_filter(filter) {}
    std::unique_ptr<NormalContext> newContext() const override {
        return std::make_unique<OctreeNormalContext>(m_texture, m_filter);
    }

private:
    const TextureAccess& m_texture;
    OctreeShaderFilter m_filter;
};

}  // namespace

const char* toString(OctreeShaderFilter f) { return f == OctreeShaderFilter::Mip ? "mip" : "point"; }

std::unique_ptr<SurfaceShader> makeOctreeShader(const TextureAccess& texture, OctreeShaderFilter filter) {
    return std::make_unique<OctreeShader>(texture, filter);
}

Result<std::unique_ptr<NormalShader>> makeOctreeNormalShader(const TextureAccess& texture, OctreeShaderFilter filter) {
    const int channels = texture.info().layout.channels;
    if (channels < 3)
        return invalidArgument("a normal texture has three channels, this one " + std::to_string(channels));
    return std::unique_ptr<NormalShader>(std::make_unique<OctreeNormalShader>(texture, filter));
}

}  // namespace octex
