// A slow, direct model of the look-up's definitions (DESIGN.md §3, lookup.h), for tests only.
//
// It shares no code with lib/src/lookup/: the texture is a map of cells, a
// virtual cell is computed recursively from the refinement mask of the
// B-spline (derived here from its two-scale relation, not copied from the
// header's weights), the finish is the cardinal B-spline by Cox–de Boor, all
// in double precision. Tests use it to build refined trees (the children's
// values the rule gives) and to check the library against it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "octex/cell.h"
#include "octex/channels.h"
#include "octex/octree.h"
#include "octex/status.h"

namespace octex::ref {

using Color = std::array<double, 4>;

/// The cardinal B-spline of order `order` (degree order - 1) on [0, order), by Cox–de Boor.
inline double cardinalBSpline(int order, double x) {
    if (x < 0.0 || x >= double(order)) return 0.0;
    if (order == 1) return 1.0;
    return (x * cardinalBSpline(order - 1, x) + (order - x) * cardinalBSpline(order - 1, x - 1.0)) / (order - 1);
}

/// Per axis, the weights of cells c - h .. c + h (n = 2h + 1 cells) at position
/// t in [0, 1] of cell c, for the B-spline of order n whose basis of cell m is
/// centred on m + 1/2.
inline std::array<double, 5> axisWeights(int n, double t) {
    std::array<double, 5> w{};
    const int h = n / 2;
    for (int k = -h; k <= h; ++k) w[size_t(k + h)] = cardinalBSpline(n, t + h - k);
    return w;
}

/// The two-scale mask of the order-n B-spline: B(x) = sum_j mask[j] B(2x - j), binom(n, j) / 2^(n-1).
inline double refinementMask(int n, int j) {
    if (j < 0 || j > n) return 0.0;
    double b = 1.0;
    for (int i = 0; i < j; ++i) b = b * (n - i) / (i + 1);
    return b / double(1 << (n - 1));
}

/// Weight of parent P in child m (one axis), from the mask: the child's basis is
/// B(2x - (m - h)), the parent's B(x - (P - h)).
inline double childWeight(int n, int64_t m, int64_t parent) { return refinementMask(n, int(m + n / 2 - 2 * parent)); }

inline int64_t floorDiv2(int64_t m) { return m >= 0 ? m / 2 : -((-m + 1) / 2); }

/// Premultiplied colour and coverage of a cell.
struct CellValue {
    Color premul{};
    double coverage = 0.0;
};

/// What a look-up gives, in double precision.
struct Lookup {
    Color value{};  ///< NaN where coverage is 0
    double coverage = 0.0;
    int depth = -1;  ///< stopping depth; -1 outside the root cube
};

/// A texture as a map of cells: leaves and interior nodes (with optional held
/// values), values linear as the library decodes them.
class Model {
public:
    Model(const ChannelLayout& layout, const RootCube& root, int maxDepth)
        : m_layout(layout), m_root(root), m_maxDepth(maxDepth) {
        m_nodes[cellKey(CellCoord{})] = std::nullopt;
    }

    const ChannelLayout& layout() const { return m_layout; }
    const RootCube& root() const { return m_root; }
    int maxDepth() const { return m_maxDepth; }
    const std::unordered_map<uint64_t, Color>& leaves() const { return m_leaves; }
    const std::unordered_map<uint64_t, std::optional<Color>>& nodes() const { return m_nodes; }

    /// A value as the layout stores it: encoded and decoded back (linear).
    Color stored(const Color& v) const {
        float in[4], out[4];
        for (int c = 0; c < 4; ++c) in[c] = float(v[size_t(c)]);
        uint8_t bytes[16];
        encodeValue(m_layout, in, bytes);
        decodeValue(m_layout, bytes, out);
        Color r{};
        for (int c = 0; c < m_layout.channels; ++c) r[size_t(c)] = out[c];
        return r;
    }

    /// Adds a leaf, making every missing ancestor a node (no held value).
    void addLeaf(const CellCoord& cell, const Color& value) {
        m_leaves[cellKey(cell)] = stored(value);
        for (CellCoord a = cell; a.depth > 0;) {
            a = a.parent();
            m_nodes.emplace(cellKey(a), std::nullopt);
        }
        m_memo.clear();
    }

    void setHeld(const CellCoord& node, const Color& value) {
        m_nodes.at(cellKey(node)) = stored(value);
        m_memo.clear();
    }

    /// The value the descent's rule gives a child of a leaf or virtual cell
    /// (mask of order n), as stored: colour premul / coverage. Also its coverage.
    std::pair<Color, double> subdividedValue(const CellCoord& child, int n) {
        const CellValue v = virtualCell(child.depth, child.i, child.j, child.k, n);
        Color c{};
        for (size_t ch = 0; ch < 4; ++ch) c[ch] = v.coverage > 0 ? v.premul[ch] / v.coverage : 0.0;
        return {c, v.coverage};
    }

    /// Replaces leaf `cell` by a node holding its value as held value and 8
    /// leaves holding `children` (child-index order).
    void split(const CellCoord& cell, const std::array<Color, 8>& children) {
        const uint64_t key = cellKey(cell);
        const Color old = m_leaves.at(key);
        m_leaves.erase(key);
        m_nodes[key] = old;
        for (int c = 0; c < 8; ++c) m_leaves[cellKey(cell.child(c))] = stored(children[size_t(c)]);
        m_memo.clear();
    }

    /// Refines leaf `cell` into the values the order-n rule gives its children
    /// (paper §4.2). Returns the children's least coverage (1 away from empty cells).
    double refine(const CellCoord& cell, int n) {
        std::array<Color, 8> kids;
        double least = 1.0;
        for (int c = 0; c < 8; ++c) {
            const auto [value, coverage] = subdividedValue(cell.child(c), n);
            kids[size_t(c)] = value;
            least = std::min(least, coverage);
        }
        split(cell, kids);
        return least;
    }

    /// The leaf holding point p, if any.
    std::optional<CellCoord> leafAt(const std::array<double, 3>& p) const {
        for (int d = 1; d <= m_maxDepth; ++d) {
            const auto c = m_root.cellAt(p, d);
            if (!c) return std::nullopt;
            if (m_leaves.count(cellKey(*c))) return c;
            if (!m_nodes.count(cellKey(*c))) return std::nullopt;
        }
        return std::nullopt;
    }

    /// The reference look-up with an n×n×n neighbourhood (n = 3 or 5).
    Lookup lookup(const std::array<double, 3>& p, int n) {
        Lookup r;
        r.value.fill(std::numeric_limits<double>::quiet_NaN());
        if (!m_root.cellAt(p, 0)) return r;
        const int h = n / 2;
        for (int d = 0; d <= kMaxDepth; ++d) {
            std::array<int64_t, 3> c{};
            std::array<double, 3> t{};
            for (int a = 0; a < 3; ++a) {
                const double u = m_root.cellUnits(p[size_t(a)], a, d);
                c[size_t(a)] = int64_t(std::floor(u));
                // Closed at the far face, as RootCube::cellAt.
                if (c[size_t(a)] == (int64_t(1) << d)) --c[size_t(a)];
                t[size_t(a)] = u - double(c[size_t(a)]);
            }
            bool anyNode = false;
            for (int z = -h; z <= h && !anyNode; ++z)
                for (int y = -h; y <= h && !anyNode; ++y)
                    for (int x = -h; x <= h && !anyNode; ++x)
                        anyNode = kind(d, c[0] + x, c[1] + y, c[2] + z) == Kind::Node;
            if (anyNode) continue;
            const auto wx = axisWeights(n, t[0]), wy = axisWeights(n, t[1]), wz = axisWeights(n, t[2]);
            CellValue sum;
            for (int z = -h; z <= h; ++z)
                for (int y = -h; y <= h; ++y)
                    for (int x = -h; x <= h; ++x) {
                        const double w = wx[size_t(x + h)] * wy[size_t(y + h)] * wz[size_t(z + h)];
                        const CellValue v = contribution(d, c[0] + x, c[1] + y, c[2] + z, n);
                        for (size_t ch = 0; ch < 4; ++ch) sum.premul[ch] += w * v.premul[ch];
                        sum.coverage += w * v.coverage;
                    }
            r.depth = d;
            r.coverage = sum.coverage;
            if (sum.coverage > 0)
                for (size_t ch = 0; ch < 4; ++ch) r.value[ch] = sum.premul[ch] / sum.coverage;
            return r;
        }
        return r;
    }

    /// The tree holding these cells, through the public API.
    Result<Octree> build() const {
        std::vector<LeafSample> samples;
        samples.reserve(m_leaves.size());
        for (const auto& [key, v] : m_leaves) {
            LeafSample s;
            s.cell = cellFromKey(key);
            encode(v, s.value.data());
            samples.push_back(s);
        }
        auto tree = buildOctree(m_layout, m_root, m_maxDepth, std::move(samples));
        if (!tree) return tree;
        for (const auto& [key, held] : m_nodes) {
            if (!held) continue;
            const Octree::Location loc = tree->locate(cellFromKey(key));
            if (loc.kind != Octree::Location::Kind::Node) return internalError("held value off a node");
            uint8_t bytes[16];
            encode(*held, bytes);
            tree->setHeldValue(loc.node, bytes);
        }
        return tree;
    }

private:
    enum class Kind { Node, Leaf, Empty, Virtual };

    void encode(const Color& v, uint8_t* bytes) const {
        float f[4];
        for (int c = 0; c < 4; ++c) f[c] = float(v[size_t(c)]);
        encodeValue(m_layout, f, bytes);
    }

    bool inside(int d, int64_t i, int64_t j, int64_t k) const {
        const int64_t n = int64_t(1) << d;
        return i >= 0 && j >= 0 && k >= 0 && i < n && j < n && k < n;
    }

    Kind kind(int d, int64_t i, int64_t j, int64_t k) const {
        if (!inside(d, i, j, k)) return d == 0 ? Kind::Empty : Kind::Virtual;
        const CellCoord c{d, uint32_t(i), uint32_t(j), uint32_t(k)};
        if (m_nodes.count(cellKey(c))) return Kind::Node;
        if (m_leaves.count(cellKey(c))) return Kind::Leaf;
        if (d == 0) return Kind::Empty;
        return m_nodes.count(cellKey(c.parent())) ? Kind::Empty : Kind::Virtual;
    }

    /// What a cell gives the look-up (and the virtual cells below it).
    CellValue contribution(int d, int64_t i, int64_t j, int64_t k, int n) {
        CellValue v;
        switch (kind(d, i, j, k)) {
            case Kind::Empty: return v;
            case Kind::Leaf:
                v.premul = m_leaves.at(cellKey(CellCoord{d, uint32_t(i), uint32_t(j), uint32_t(k)}));
                v.coverage = 1.0;
                return v;
            case Kind::Node: {
                const auto& held = m_nodes.at(cellKey(CellCoord{d, uint32_t(i), uint32_t(j), uint32_t(k)}));
                if (held) {
                    v.premul = *held;
                    v.coverage = 1.0;
                }
                return v;
            }
            case Kind::Virtual: return virtualCell(d, i, j, k, n);
        }
        return v;
    }

    /// A cell made from the parents around it with the order-n mask.
    CellValue virtualCell(int d, int64_t i, int64_t j, int64_t k, int n) {
        const auto key = std::make_tuple(n, d, i, j, k);
        if (auto it = m_memo.find(key); it != m_memo.end()) return it->second;
        CellValue sum;
        const int64_t pi = floorDiv2(i), pj = floorDiv2(j), pk = floorDiv2(k);
        for (int64_t z = pk - 2; z <= pk + 2; ++z)
            for (int64_t y = pj - 2; y <= pj + 2; ++y)
                for (int64_t x = pi - 2; x <= pi + 2; ++x) {
                    const double w = childWeight(n, i, x) * childWeight(n, j, y) * childWeight(n, k, z);
                    if (w == 0.0) continue;
                    const CellValue v = contribution(d - 1, x, y, z, n);
                    for (size_t ch = 0; ch < 4; ++ch) sum.premul[ch] += w * v.premul[ch];
                    sum.coverage += w * v.coverage;
                }
        m_memo.emplace(key, sum);
        return sum;
    }

    ChannelLayout m_layout;
    RootCube m_root;
    int m_maxDepth;
    std::unordered_map<uint64_t, Color> m_leaves;
    std::unordered_map<uint64_t, std::optional<Color>> m_nodes;
    std::map<std::tuple<int, int, int64_t, int64_t, int64_t>, CellValue> m_memo;
};

}  // namespace octex::ref
