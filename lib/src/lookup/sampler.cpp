// Sampler: the point in cells, the descent its filter and texture call for, and the last stencil.
#include "octex/lookup.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "filtered_descent.h"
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
    lookup::FilteredDescent filtered;
    Stencil stencil;  // what lastStencil() reports, built on demand

    void forget() {
        smooth.forget();
        quartic.forget();
        uniformSmooth.forget();
        uniformQuartic.forget();
        nearest.forget();
        filtered.forget();
        state.stencil.cells = nullptr;
        state.stencil.size = 0;
        state.stencilStale = true;
    }

    // Sets the point's cell; false (out set to no colour) outside the cube.
    bool locate(const std::array<double, 3>& p, float* out) {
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
                return false;
            }
            s.units[size_t(a)] = u;
            s.q[size_t(a)] = std::min(int64_t(u), int64_t(cells) - 1);  // closed at the far faces
        }
        return true;
    }

    // The point look-up of the located point.
    Status pointLookup(Filter filter, float* out) {
        lookup::SamplerState& s = state;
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

    Status sample(const std::array<double, 3>& p, Filter filter, float* out) {
        if (!locate(p, out)) return Status::ok();
        return pointLookup(filter, out);
    }

    // The filtered look-up (lookup.h, Minification).
    Status sample(const std::array<double, 3>& p, double width, Filter filter, float* out) {
        if (!(width >= 0.0)) return invalidArgument("footprint width " + std::to_string(width) + " is not >= 0");
        if (width == 0.0) return sample(p, filter, out);
        if (!locate(p, out)) return Status::ok();
        lookup::SamplerState& s = state;
        const double level = std::max(std::log2(s.info.root.edge / width), 0.0);
        if (level >= double(s.depth)) return pointLookup(filter, out);
        const int coarse = int(level);
        const double t = level - double(coarse);
        const int channels = s.decoder.channels();
        float values[2][4];
        bool usePoint[2] = {false, false};
        const int levels = t > 0.0 ? 2 : 1;
        for (int k = 0; k < levels; ++k) {
            if (coarse + k >= s.depth) {
                usePoint[k] = true;
                continue;
            }
            Status status = filtered.levelValue(s, coarse + k, values[k], &usePoint[k]);
            if (!status) {
                forget();
                return status;
            }
        }
        if (usePoint[0] || (levels == 2 && usePoint[1])) {
            float point[4];
            OCTEX_RETURN_IF_ERROR(pointLookup(filter, point));
            for (int k = 0; k < levels; ++k)
                if (usePoint[k]) std::copy(point, point + channels, values[k]);
        }
        if (levels == 1 || std::isnan(values[1][0])) {
            std::copy(values[0], values[0] + channels, out);
            return Status::ok();
        }
        if (std::isnan(values[0][0])) {
            std::copy(values[1], values[1] + channels, out);
            return Status::ok();
        }
        for (int ch = 0; ch < channels; ++ch)
            out[ch] = float((1.0 - t) * double(values[0][ch]) + t * double(values[1][ch]));
        return Status::ok();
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

Status Sampler::sample(const std::array<double, 3>& p, double width, Filter filter, float* out) {
    return m_impl->sample(p, width, filter, out);
}

const Stencil& Sampler::lastStencil() const { return m_impl->buildStencil(); }

void Sampler::reset() {
    m_impl->forget();
    m_impl->state.session->release();
}

const SamplerStats& Sampler::stats() const { return m_impl->state.stats; }

bool smoothStencilAt(const RootCube& root, int depth, const std::array<double, 3>& p, SmoothStencil& out) {
    // As Impl::locate() and SamplerState::finish() do for a texture of this depth.
    const double cells = std::ldexp(1.0, depth);
    std::array<double, 3> units, local;
    std::array<int64_t, 3> centre;
    for (int a = 0; a < 3; ++a) {
        const double u = root.cellUnits(p[size_t(a)], a, depth);
        if (!(u >= 0.0 && u <= cells)) return false;
        units[size_t(a)] = u;
        centre[size_t(a)] = std::min(int64_t(u), int64_t(cells) - 1);
        local[size_t(a)] = units[size_t(a)] - double(centre[size_t(a)]);
    }
    out.centre = centre;
    lookup::stencilWeights<3>(local, out.weights.data());
    return true;
}

}  // namespace octex
