// SamplerState: what all descents share: the point, the session, the stats, the stencil (look-up internal).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "bspline.h"
#include "neighbourhood.h"
#include "octex/lookup.h"
#include "value_decoder.h"

namespace octex::lookup {

// Where the cells of the last Smooth or Quartic look-up are (lastStencil()
// copies them out on demand).
struct StencilCells {
    const Cell* cells = nullptr;  // nullptr: a neighbourhood without colour
    int size = 0, depth = 0;
    std::array<int64_t, 3> centre{};
    std::array<double, 3> local{};
};

struct SamplerState {
    explicit SamplerState(const TextureAccess& texture)
        : info(texture.info()), session(texture.newSession()), decoder(info.layout), depth(info.maxDepth) {
        for (int k = 0; k <= kMaxDepth; ++k) unitScale[size_t(k)] = std::ldexp(1.0, -k);
    }

    TextureInfo info;
    std::unique_ptr<NodeSession> session;
    ValueDecoder decoder;
    int depth;                                      // the texture's max depth: q is in cells of this depth
    std::array<int64_t, 3> q{};                     // the point's cell at `depth`
    std::array<double, 3> units{};                  // the point in cells of `depth`
    std::array<double, kMaxDepth + 1> unitScale{};  // 2^-k
    SamplerStats stats;
    Status failure;  // why interiorChild() failed
    StencilCells stencil;
    bool stencilStale = true;  // stencil changed since lastStencil() last copied it

    // Levels 0..shared hold the same cells for this point as for the one whose
    // cell at the texture's depth was `last`.
    int sharedDepth(const std::array<int64_t, 3>& last) const {
        const uint64_t diff = uint64_t(q[0] ^ last[0]) | uint64_t(q[1] ^ last[1]) | uint64_t(q[2] ^ last[2]);
        const int bits = diff ? 64 - __builtin_clzll(diff) : 0;
        return depth - bits;
    }

    // Which child of its cell at depth d the point's cell at depth d + 1 is.
    int childBits(int d) const {
        const int s = depth - d - 1;
        return int((q[0] >> s) & 1) | int((q[1] >> s) & 1) << 1 | int((q[2] >> s) & 1) << 2;
    }

    // The node of interior child `child` of node `parent` at depth d, into
    // `out`; false with `failure` set when its block cannot be loaded.
    __attribute__((always_inline)) bool interiorChild(const NodeBlock* block, uint32_t parent, int child, int d,
                                                      PathNode& out) {
        const uint32_t number = block->child(parent, child);
        if (__builtin_expect(block->linkDepth != d, 1)) {
            out = {block, number};
            return true;
        }
        Result<const NodeBlock*> linked = session->linked(number);
        if (!linked) {
            failure = linked.status();
            return false;
        }
        out = {*linked, 0};
        return true;
    }

    // NaN in every channel: the point has no colour.
    void noColour(float* out) const {
        for (int ch = 0; ch < decoder.channels(); ++ch) out[ch] = kNaN;
    }

    // The B-spline over the N×N×N cells of a level at depth d, and the stencil.
    template <int N>
    void finish(const Level<N>& level, int d, float* out) {
        std::array<double, 3> local;
        for (int a = 0; a < 3; ++a) {
            // Scaling by a power of two is exact: the same units as cellUnits at depth d.
            local[size_t(a)] = units[size_t(a)] * unitScale[size_t(depth - d)] - double(level.centre[size_t(a)]);
        }
        evaluateBspline<N>(level.cells, local, decoder.channels(), out);
        stencil = {level.cells, N, d, level.centre, local};
        stencilStale = true;
    }
};

}  // namespace octex::lookup
