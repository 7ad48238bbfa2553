// Cell addressing: Morton codes, depth-first order, and the root cube's geometry.
#include "octex/cell.h"

#include <algorithm>
#include <cmath>

namespace octex {

namespace {
// Spreads the low 21 bits of v so that bit n moves to bit 3n.
uint64_t spreadBits(uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
}

uint32_t compactBits(uint64_t v) {
    v &= 0x1249249249249249ull;
    v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ull;
    v = (v ^ (v >> 4)) & 0x100f00f00f00f00full;
    v = (v ^ (v >> 8)) & 0x1f0000ff0000ffull;
    v = (v ^ (v >> 16)) & 0x1f00000000ffffull;
    v = (v ^ (v >> 32)) & 0x1fffff;
    return uint32_t(v);
}
}  // namespace

uint64_t mortonEncode(uint32_t i, uint32_t j, uint32_t k) {
    return spreadBits(i) | spreadBits(j) << 1 | spreadBits(k) << 2;
}

void mortonDecode(uint64_t code, uint32_t& i, uint32_t& j, uint32_t& k) {
    i = compactBits(code);
    j = compactBits(code >> 1);
    k = compactBits(code >> 2);
}

uint64_t cellKey(const CellCoord& c) { return (uint64_t(1) << (3 * c.depth)) | mortonEncode(c.i, c.j, c.k); }

CellCoord cellFromKey(uint64_t key) {
    CellCoord c;
    c.depth = (63 - __builtin_clzll(key)) / 3;
    mortonDecode(key & ((uint64_t(1) << (3 * c.depth)) - 1), c.i, c.j, c.k);
    return c;
}

bool depthFirstLess(const CellCoord& a, const CellCoord& b) {
    const int d = std::min(a.depth, b.depth);
    const uint64_t ma = mortonEncode(a.i, a.j, a.k) >> (3 * (a.depth - d));
    const uint64_t mb = mortonEncode(b.i, b.j, b.k) >> (3 * (b.depth - d));
    if (ma != mb) return ma < mb;
    return a.depth < b.depth;  // the ancestor first
}

bool contains(const CellCoord& outer, const CellCoord& inner) {
    return outer.depth <= inner.depth && inner.ancestor(outer.depth) == outer;
}

std::optional<CellCoord> offsetCell(const CellCoord& c, int dx, int dy, int dz) {
    const int64_t n = int64_t(1) << c.depth;
    const int64_t i = int64_t(c.i) + dx, j = int64_t(c.j) + dy, k = int64_t(c.k) + dz;
    if (i < 0 || j < 0 || k < 0 || i >= n || j >= n || k >= n) return std::nullopt;
    return CellCoord{c.depth, uint32_t(i), uint32_t(j), uint32_t(k)};
}

RootCube RootCube::around(const std::array<double, 3>& boxMin, const std::array<double, 3>& boxMax, int maxDepth) {
    double extent = 0.0;
    for (int a = 0; a < 3; ++a) extent = std::max(extent, boxMax[a] - boxMin[a]);
    if (!(extent > 0.0)) extent = std::max(1e-6, 1e-6 * std::abs(boxMin[0]));
    // edge = extent + 2 · edge / 2^maxDepth: one finest cell of margin on every side.
    const double edge = extent / (1.0 - 2.0 / std::ldexp(1.0, std::max(maxDepth, 2)));
    RootCube cube;
    cube.edge = edge;
    for (int a = 0; a < 3; ++a) cube.origin[a] = 0.5 * (boxMin[a] + boxMax[a]) - 0.5 * edge;
    return cube;
}

bool isValidRootCube(const RootCube& cube) {
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(cube.origin[size_t(a)]) || !std::isfinite(cube.origin[size_t(a)] + cube.edge)) return false;
    }
    return std::isfinite(cube.edge) && cube.edge > 0.0;
}

double RootCube::cellEdge(int depth) const { return std::ldexp(edge, -depth); }

std::array<double, 3> RootCube::cellMin(const CellCoord& c) const {
    const double e = cellEdge(c.depth);
    return {origin[0] + c.i * e, origin[1] + c.j * e, origin[2] + c.k * e};
}

std::array<double, 3> RootCube::cellCenter(const CellCoord& c) const {
    const double e = cellEdge(c.depth);
    return {origin[0] + (c.i + 0.5) * e, origin[1] + (c.j + 0.5) * e, origin[2] + (c.k + 0.5) * e};
}

std::optional<CellCoord> RootCube::cellAt(const std::array<double, 3>& p, int depth) const {
    const double cells = std::ldexp(1.0, depth);
    uint32_t ijk[3];
    for (int a = 0; a < 3; ++a) {
        const double u = cellUnits(p[size_t(a)], a, depth);
        if (!(u >= 0.0 && u <= cells)) return std::nullopt;  // outside, or NaN
        ijk[a] = uint32_t(std::min(std::floor(u), cells - 1.0));
    }
    return CellCoord{depth, ijk[0], ijk[1], ijk[2]};
}

}  // namespace octex
