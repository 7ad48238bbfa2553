// The finish of the N×N×N look-ups: the B-spline basis and its value over a level (internal to the look-up).
#pragma once

#include <array>

#include "neighbourhood.h"

namespace octex::lookup {

// The uniform B-spline basis of degree N-1 on the cell holding the point, at
// local coordinate t in [0, 1], for the N cells around it.
template <int N>
inline void basis(double t, float* w) {
    static_assert(N == 3 || N == 5, "the look-ups are tri-quadratic or tri-quartic");
    if constexpr (N == 3) {
        const double s = 1.0 - t;
        w[0] = float(0.5 * s * s);
        w[1] = float(0.75 - (t - 0.5) * (t - 0.5));
        w[2] = float(0.5 * t * t);
    } else {
        const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, s = 1.0 - t;
        w[0] = float(s * s * s * s / 24.0);
        w[1] = float((-4.0 * t4 + 12.0 * t3 - 6.0 * t2 - 12.0 * t + 11.0) / 24.0);
        w[2] = float((6.0 * t4 - 12.0 * t3 - 6.0 * t2 + 12.0 * t + 11.0) / 24.0);
        w[3] = float((-4.0 * t4 + 4.0 * t3 + 6.0 * t2 + 4.0 * t + 1.0) / 24.0);
        w[4] = float(t4 / 24.0);
    }
}

// The weight of each of the N×N×N cells (x fastest) in the B-spline at
// `local` in the centre cell: the products of the per-axis bases, in single
// precision. The one place the finish's weights are made: evaluateBspline()
// and smoothStencilAt() (lookup.h, the fit of uv_fit.h) both use it.
template <int N>
inline void stencilWeights(const std::array<double, 3>& local, float* k) {
    float w[3][N];
    for (int a = 0; a < 3; ++a) basis<N>(local[size_t(a)], w[a]);
    for (int iz = 0; iz < N; ++iz) {
        for (int iy = 0; iy < N; ++iy) {
            const float wyz = w[1][iy] * w[2][iz];
            for (int ix = 0; ix < N; ++ix) *k++ = wyz * w[0][ix];
        }
    }
}

// The B-spline whose coefficients are the N×N×N cells (x fastest) at `local`
// in the centre cell: `channels` values into out, NaN in each where the
// coverage there is 0.
template <int N>
inline void evaluateBspline(const Cell* cells, const std::array<double, 3>& local, int channels, float* out) {
    float k[N * N * N];
    stencilWeights<N>(local, k);
    // Four channels side by side (one vector operation), then the coverage;
    // an empty cell adds zeros.
    Float4 v = {0.0f, 0.0f, 0.0f, 0.0f};
    float cov = 0.0f;
    for (int n = 0; n < N * N * N; ++n) {
        v += k[n] * cells[n].v;
        cov += k[n] * cells[n].w;
    }
    for (int ch = 0; ch < channels; ++ch) out[ch] = cov > 0.0f ? v[ch] / cov : kNaN;
}

}  // namespace octex::lookup
