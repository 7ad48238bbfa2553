// Cells of the octree: the root cube, cell coordinates and Morton keys (DESIGN.md §1).
//
// The root cube is split `depth` times: a cell is (depth, i, j, k) with
// 0 <= i, j, k < 2^depth, its edge `root.edge / 2^depth`. The child of a cell
// with index c (0..7) has c = x | y << 1 | z << 2, x/y/z being the low bit of
// its i/j/k. All addressing is in double precision: a depth-20 cell is only a
// few float32 ulps wide.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace octex {

/// Deepest level a texture may have. Morton keys hold up to 21 levels.
inline constexpr int kMaxDepth = 20;

/// A cell of the octree.
struct CellCoord {
    int depth = 0;
    uint32_t i = 0, j = 0, k = 0;

    /// The cell one level up (precondition: depth > 0).
    CellCoord parent() const { return {depth - 1, i >> 1, j >> 1, k >> 1}; }
    /// The child with index c (0..7).
    CellCoord child(int c) const {
        return {depth + 1, (i << 1) | (c & 1u), (j << 1) | ((c >> 1) & 1u), (k << 1) | ((c >> 2) & 1u)};
    }
    /// This cell's index among its parent's children (precondition: depth > 0).
    int childIndex() const { return int((i & 1u) | ((j & 1u) << 1) | ((k & 1u) << 2)); }
    /// The ancestor at `d` <= depth.
    CellCoord ancestor(int d) const {
        const int s = depth - d;
        return {d, i >> s, j >> s, k >> s};
    }
    bool operator==(const CellCoord& o) const { return depth == o.depth && i == o.i && j == o.j && k == o.k; }
    bool operator!=(const CellCoord& o) const { return !(*this == o); }
};

/// Interleaves the bits of i, j, k (i lowest): the Morton code of a cell within its depth.
uint64_t mortonEncode(uint32_t i, uint32_t j, uint32_t k);
/// The inverse of mortonEncode.
void mortonDecode(uint64_t code, uint32_t& i, uint32_t& j, uint32_t& k);

/// A key unique across depths: a 1 bit above the 3·depth Morton bits. Sorting
/// keys of cells that do not contain each other gives depth-first order only
/// after aligning them to a common depth; see depthFirstLess().
uint64_t cellKey(const CellCoord& c);
/// The inverse of cellKey (precondition: key came from cellKey).
CellCoord cellFromKey(uint64_t key);

/// Depth-first (pre-order, Morton) order: an ancestor comes before its
/// descendants, siblings by child index.
bool depthFirstLess(const CellCoord& a, const CellCoord& b);

/// Whether `outer` is `inner` or one of its ancestors.
bool contains(const CellCoord& outer, const CellCoord& inner);

/// The cell at c's depth offset by (dx, dy, dz) cells from c, or nothing when
/// it is outside the cube.
std::optional<CellCoord> offsetCell(const CellCoord& c, int dx, int dy, int dz);

/// 2^d for d = 0..kMaxDepth, exactly.
struct PowersOfTwo {
    double of[kMaxDepth + 1];
    constexpr PowersOfTwo() : of() {
        double p = 1.0;
        for (int d = 0; d <= kMaxDepth; ++d, p *= 2.0) of[d] = p;
    }
};
inline constexpr PowersOfTwo kPowersOfTwo{};

/// The axis-aligned cube the octree subdivides.
struct RootCube {
    std::array<double, 3> origin{0.0, 0.0, 0.0};  ///< minimum corner
    double edge = 1.0;                            ///< edge length (> 0)

    /// The cube of DESIGN.md §1 around a bounding box: centred on it, its edge
    /// the largest extent plus one cell of depth `maxDepth` of margin on every
    /// side (at maxDepth 1, where that is impossible, a depth-2 cell). A
    /// degenerate (flat or point) box still gets a positive edge.
    static RootCube around(const std::array<double, 3>& boxMin, const std::array<double, 3>& boxMax, int maxDepth);

    /// Edge of a cell at `depth`.
    double cellEdge(int depth) const;
    /// Minimum corner of a cell.
    std::array<double, 3> cellMin(const CellCoord& c) const;
    /// Centre of a cell.
    std::array<double, 3> cellCenter(const CellCoord& c) const;
    /// Coordinate x on `axis` in units of cells at `depth`: the cell holding x
    /// is its floor. Every computation of which cell holds a point uses this
    /// one expression, so they agree bit for bit on cell boundaries.
    /// (Scaling by a power of two is exact: the same as std::ldexp, faster.)
    double cellUnits(double x, int axis, int depth) const {
        return (x - origin[size_t(axis)]) / edge * kPowersOfTwo.of[depth];
    }
    /// The cell at `depth` holding point p (closed at the cube's far faces),
    /// or nothing when p is outside the cube or not finite.
    std::optional<CellCoord> cellAt(const std::array<double, 3>& p, int depth) const;

    bool operator==(const RootCube& o) const { return origin == o.origin && edge == o.edge; }
    bool operator!=(const RootCube& o) const { return !(*this == o); }
};

/// Whether the cube's origin and far corner are finite and its edge positive.
bool isValidRootCube(const RootCube& cube);

}  // namespace octex
