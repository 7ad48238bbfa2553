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

namespace {

// The cells of one axis a polygon's extent there may reach, within [lo, hi]
// (candidateCells' rule: a part beyond is at most a touch, which no cell owns).
std::pair<int64_t, int64_t> extentCells(const ClipVertex* v, size_t n, int axis, int64_t lo, int64_t hi) {
    double mn = v[0].position[axis], mx = mn;
    for (size_t i = 1; i < n; ++i) {
        mn = std::min(mn, v[i].position[axis]);
        mx = std::max(mx, v[i].position[axis]);
    }
    return {std::max<int64_t>(lo, int64_t(std::floor(mn))), std::min<int64_t>(hi, int64_t(std::floor(mx)))};
}

using ClipBuffers = ClipVertex[2][kClipBufferVertices];

// `in` (n vertices) clipped to the box's two planes across `axis`
// (clipToBoxPlane's 2·axis, then 2·axis + 1): the vertices in out[0], their number returned.
size_t clipToAxis(const ClipVertex* in, size_t n, int axis, const Vec3d& bmin, const Vec3d& bmax, ClipBuffers& out) {
    n = clipToBoxPlane(in, n, 2 * axis, bmin, bmax, out[1]);
    return n == 0 ? 0 : clipToBoxPlane(out[1], n, 2 * axis + 1, bmin, bmax, out[0]);
}

}  // namespace

void forEachCellPart(const RasterTriangle& tri, int depth, const CellRange& range,
                     const std::function<void(const CellCoord&, const ClippedPolygon&)>& visit) {
    ClipVertex corners[3] = {{tri[0], {1.0, 0.0, 0.0}}, {tri[1], {0.0, 1.0, 0.0}}, {tri[2], {0.0, 0.0, 1.0}}};
    ClipBuffers slab, row, cell;
    for (int64_t i = range.lo[0]; i <= range.hi[0]; ++i) {
        Vec3d bmin{double(i), 0.0, 0.0}, bmax{double(i + 1), 0.0, 0.0};
        const size_t ns = clipToAxis(corners, 3, 0, bmin, bmax, slab);
        if (ns == 0) continue;
        const auto [jlo, jhi] = extentCells(slab[0], ns, 1, range.lo[1], range.hi[1]);
        for (int64_t j = jlo; j <= jhi; ++j) {
            bmin[1] = double(j);
            bmax[1] = double(j + 1);
            const size_t nr = clipToAxis(slab[0], ns, 1, bmin, bmax, row);
            if (nr == 0) continue;
            const auto [klo, khi] = extentCells(row[0], nr, 2, range.lo[2], range.hi[2]);
            for (int64_t k = klo; k <= khi; ++k) {
                bmin[2] = double(k);
                bmax[2] = double(k + 1);
                const size_t nc = clipToAxis(row[0], nr, 2, bmin, bmax, cell);
                if (nc == 0) continue;
                const ClippedPolygon part = finishClip(cell[0], nc);
                if (!cellOwnsPart(part, bmax) || !triangleBoxOverlap(tri[0], tri[1], tri[2], bmin, bmax)) continue;
                visit(CellCoord{depth, uint32_t(i), uint32_t(j), uint32_t(k)}, part);
            }
        }
    }
}

}  // namespace octex
