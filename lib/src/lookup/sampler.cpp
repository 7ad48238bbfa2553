// Sampler: the point in cells, the descent its filter and texture call for, and the last stencil.
#include "octex/lookup.h"

#include <algorithm>
#include <string>

#include "general_descent.h"
#include "nearest_descent.h"
#include "sampler_state.h"
#include "uniform_descent.h"

namespace octex {

struct Sampler::Impl {
    explicit Impl(const TextureAccess& texture)
        : state(texture),
          uniform(state.info.leafDepth >= 1 && state.info.leafDepth <= state.info.maxDepth &&
                  !state.info.hasHeldValues) {}

    lookup::SamplerState state;
    bool uniform;  // leaves at one depth, no held values: the uniform descents
    lookup::GeneralDescent<3> smooth;
    lookup::GeneralDescent<5> quartic;
    lookup::UniformDescent<3> uniformSmooth;
    lookup::UniformDescent<5> uniformQuartic;
    lookup::NearestDescent nearest;
    Stencil stencil;  // what lastStencil() reports, built on demand

    void forget() {
        smooth.forget();
        quartic.forget();
        uniformSmooth.forget();
        uniformQuartic.forget();
        nearest.forget();
        state.stencil.cells = nullptr;
        state.stencil.size = 0;
        state.stencilStale = true;
    }

    Status sample(const std::array<double, 3>& p, Filter filter, float* out) {
        lookup::SamplerState& s = state;
        ++s.stats.lookups;
        if (s.session->heldBlocks() > kMaxHeldBlocks) {
            forget();
            s.session->release();
        }
        const double cells = s.unitScale[0] / s.unitScale[size_t(s.depth)];
        for (int a = 0; a < 3; ++a) {
            const double u = s.info.root.cellUnits(p[size_t(a)], a, s.depth);
            if (!(u >= 0.0 && u <= cells)) {  // outside the cube, or NaN
                s.noColour(out);
                return Status::ok();
            }
            s.units[size_t(a)] = u;
            s.q[size_t(a)] = std::min(int64_t(u), int64_t(cells) - 1);  // closed at the far faces
        }
        Status result;
        switch (filter) {
            case Filter::Nearest: result = nearest.lookup(s, out); break;
            case Filter::Smooth: result = uniform ? uniformSmooth.lookup(s, out) : smooth.lookup(s, out); break;
            case Filter::Quartic: result = uniform ? uniformQuartic.lookup(s, out) : quartic.lookup(s, out); break;
            default: result = invalidArgument("unknown filter " + std::to_string(int(filter)));
        }
        if (!result) forget();
        return result;
    }

    const Stencil& buildStencil() {
        if (!state.stencilStale) return stencil;
        state.stencilStale = false;
        const lookup::StencilCells& from = state.stencil;
        const size_t cells = size_t(from.size) * size_t(from.size) * size_t(from.size);
        stencil.size = from.size;
        stencil.depth = from.depth;
        stencil.centre = from.centre;
        stencil.local = from.local;
        stencil.premultiplied.resize(cells);
        stencil.coverage.resize(cells);
        for (size_t n = 0; n < cells; ++n) {  // no cells kept: a neighbourhood without colour
            for (int ch = 0; ch < 4; ++ch)
                stencil.premultiplied[n][size_t(ch)] = from.cells ? from.cells[n].v[ch] : 0.0f;
            stencil.coverage[n] = from.cells ? from.cells[n].w : 0.0f;
        }
        return stencil;
    }
};

Sampler::Sampler(const TextureAccess& texture) : m_impl(std::make_unique<Impl>(texture)) {}
Sampler::~Sampler() = default;

const TextureInfo& Sampler::info() const { return m_impl->state.info; }

Status Sampler::sample(const std::array<double, 3>& p, Filter filter, float* out) {
    return m_impl->sample(p, filter, out);
}

const Stencil& Sampler::lastStencil() const { return m_impl->buildStencil(); }

void Sampler::reset() {
    m_impl->forget();
    m_impl->state.session->release();
}

const SamplerStats& Sampler::stats() const { return m_impl->state.stats; }

}  // namespace octex
