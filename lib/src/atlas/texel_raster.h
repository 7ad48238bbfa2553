// The texels a triangle overlaps in texel space: a chart's footprint
// (atlas_pack.h) is the union over its triangles. Internal to lib/src/atlas.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace octex::atlas {

using TexelPoint = std::array<double, 2>;
using TexelTriangle = std::array<TexelPoint, 3>;

/// Whether triangle `t` and the closed square of texel (x, y),
/// [x, x + 1] × [y, y + 1], meet (separating axes: the triangle's three edge
/// normals, the two axes being the caller's bounding box; touching is meeting).
inline bool triangleMeetsTexel(const TexelTriangle& t, int64_t x, int64_t y) {
    const double x0 = double(x), y0 = double(y), x1 = x0 + 1.0, y1 = y0 + 1.0;
    for (int e = 0; e < 3; ++e) {
        const TexelPoint& a = t[size_t(e)];
        const TexelPoint& b = t[size_t((e + 1) % 3)];
        const TexelPoint& c = t[size_t((e + 2) % 3)];
        // The edge's normal, pointing to the side of the third corner.
        double nx = a[1] - b[1], ny = b[0] - a[0];
        const double side = nx * (c[0] - a[0]) + ny * (c[1] - a[1]);
        if (side == 0.0) continue;  // no area: the bounding box alone decides
        if (side < 0.0) nx = -nx, ny = -ny;
        const double limit = nx * a[0] + ny * a[1];
        // The square's corner farthest along the normal.
        const double far = std::max(nx * x0, nx * x1) + std::max(ny * y0, ny * y1);
        if (far < limit) return false;
    }
    return true;
}

/// Calls visit(x, y) for every texel that triangle `t` meets, row by row
/// (y, then x increasing), within its bounding box.
template <typename Visit>
void forEachTexelMet(const TexelTriangle& t, Visit&& visit) {
    const double minX = std::min({t[0][0], t[1][0], t[2][0]});
    const double maxX = std::max({t[0][0], t[1][0], t[2][0]});
    const double minY = std::min({t[0][1], t[1][1], t[2][1]});
    const double maxY = std::max({t[0][1], t[1][1], t[2][1]});
    const int64_t xa = int64_t(std::ceil(minX)) - 1, xb = int64_t(std::floor(maxX));
    const int64_t ya = int64_t(std::ceil(minY)) - 1, yb = int64_t(std::floor(maxY));
    for (int64_t y = ya; y <= yb; ++y)
        for (int64_t x = xa; x <= xb; ++x)
            if (triangleMeetsTexel(t, x, y)) visit(x, y);
}

}  // namespace octex::atlas
