// The cells that hold part of a triangle (see triangle_cells.h).
#include "octex/triangle_cells.h"

#include <algorithm>
#include <cmath>

#include "octex/vec3.h"

namespace octex {

bool hasArea(const RasterTriangle& tri) {
    const Vec3d e0 = sub(tri[1], tri[0]), e1 = sub(tri[2], tri[0]), e2 = sub(tri[2], tri[1]);
    const double longest2 =
        std::max({e0[0] * e0[0] + e0[1] * e0[1] + e0[2] * e0[2], e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2],
                  e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]});
    const double n = length(cross(e0, e1));
    return n > 1e-14 * longest2;
}

RasterTriangle inCellUnits(const RootCube& root, const RasterTriangle& tri, int depth) {
    RasterTriangle out;
    for (int v = 0; v < 3; ++v)
        for (int a = 0; a < 3; ++a) out[size_t(v)][size_t(a)] = root.cellUnits(tri[size_t(v)][size_t(a)], a, depth);
    return out;
}

std::optional<CellRange> candidateCells(const RasterTriangle& tri, int depth) {
    const int64_t cells = int64_t(1) << depth;
    CellRange r;
    for (size_t a = 0; a < 3; ++a) {
        const double mn = std::min({tri[0][a], tri[1][a], tri[2][a]});
        const double mx = std::max({tri[0][a], tri[1][a], tri[2][a]});
        r.lo[a] = std::max<int64_t>(int64_t(std::floor(std::clamp(mn, -2.0, double(cells) + 2.0))), 0);
        r.hi[a] = std::min<int64_t>(int64_t(std::floor(std::clamp(mx, -2.0, double(cells) + 2.0))), cells - 1);
        if (r.lo[a] > r.hi[a]) return std::nullopt;
    }
    return r;
}

bool cellHoldsPart(const RasterTriangle& tri, const CellCoord& cell, ClippedPolygon* part) {
    const Vec3d bmin{double(cell.i), double(cell.j), double(cell.k)};
    const Vec3d bmax{double(cell.i + 1), double(cell.j + 1), double(cell.k + 1)};
    if (!triangleBoxOverlap(tri[0], tri[1], tri[2], bmin, bmax)) return false;
    const ClippedPolygon clipped = clipTriangleToBox(tri[0], tri[1], tri[2], bmin, bmax);
    if (!cellOwnsPart(clipped, bmax)) return false;
    if (part != nullptr) *part = clipped;
    return true;
}

}  // namespace octex
