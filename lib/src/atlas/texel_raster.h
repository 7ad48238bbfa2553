// The texels a triangle meets in texel space: a chart's footprint
// (atlas_pack.h) is the union over its triangles. The one rule the packing
// and the bake share. Internal to lib/src/atlas.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace octex::atlas {

using TexelPoint = std::array<double, 2>;
using TexelTriangle = std::array<TexelPoint, 3>;

/// How far texel squares are grown against rounding, in texels.
constexpr double kTexelSlack = 1e-7;

/// Calls visit(y, xFirst, xLast) for every row y (in increasing order) in
/// which triangle `t` meets texels xFirst..xLast: the closed squares
/// [x, x + 1] × [y, y + 1], grown by kTexelSlack, that meet it (a corner on
/// a texel boundary meets the texels on both sides). Rows and columns may be
/// negative or past a map: the caller clips them.
template <typename Visit>
void forEachTexelRow(const TexelTriangle& t, Visit&& visit) {
    const double yMin = std::min({t[0][1], t[1][1], t[2][1]}) - kTexelSlack;
    const double yMax = std::max({t[0][1], t[1][1], t[2][1]}) + kTexelSlack;
    const int64_t rowFirst = int64_t(std::ceil(yMin)) - 1, rowLast = int64_t(std::floor(yMax));
    for (int64_t j = rowFirst; j <= rowLast; ++j) {
        // The x-extent of the triangle inside the slab [j, j + 1] (grown): its edges clipped to it.
        const double s0 = double(j) - kTexelSlack, s1 = double(j + 1) + kTexelSlack;
        double xMin = std::numeric_limits<double>::infinity(), xMax = -xMin;
        for (size_t e = 0; e < 3; ++e) {
            const TexelPoint& u = t[e];
            const TexelPoint& v = t[(e + 1) % 3];
            double t0 = 0.0, t1 = 1.0;
            const double dy = v[1] - u[1];
            if (dy == 0.0) {
                if (u[1] < s0 || u[1] > s1) continue;
            } else {
                double ta = (s0 - u[1]) / dy, tb = (s1 - u[1]) / dy;
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
                if (t0 > t1) continue;
            }
            for (const double s : {t0, t1}) {
                const double x = u[0] + s * (v[0] - u[0]);
                xMin = std::min(xMin, x);
                xMax = std::max(xMax, x);
            }
        }
        if (!(xMin <= xMax)) continue;
        const int64_t first = int64_t(std::ceil(xMin - kTexelSlack)) - 1;
        const int64_t last = int64_t(std::floor(xMax + kTexelSlack));
        if (first <= last) visit(j, first, last);
    }
}

}  // namespace octex::atlas
