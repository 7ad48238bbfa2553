// SmoothStoredStencil: the Smooth descent of general_descent.cpp carried symbolically, each cell a sparse
// combination of stored values (leaf values, held values) and its coverage.
#include <algorithm>
#include <cmath>
#include <vector>

#include "bspline.h"
#include "octex/lookup.h"
#include "octex/octree.h"
#include "step_tables.h"

namespace octex {

namespace {

constexpr int N = 3;
constexpr int kCells = N * N * N;
constexpr int kCentre = N / 2 + N * (N / 2 + N * (N / 2));

// One cell of a symbolic neighbourhood: terms [first, first + count) of its
// level, its coverage as the look-up computes it (single precision, the same
// order), and the node it is when it is one.
struct SymCell {
    uint32_t first = 0, count = 0;
    float w = 0.0f;
    bool isNode = false;
    uint32_t node = 0;
};

struct SymLevel {
    std::array<int64_t, 3> centre{};
    bool anyNode = false, anyColour = false;
    SymCell cells[kCells];
    std::vector<StoredWeight> terms;
};

// Sorts terms [from, end) by value and adds those of one value, in a fixed
// order (the stable sort keeps the order they were made in).
void combine(std::vector<StoredWeight>& terms, size_t from) {
    const auto by = [](const StoredWeight& a, const StoredWeight& b) { return a.value < b.value; };
    std::stable_sort(terms.begin() + std::ptrdiff_t(from), terms.end(), by);
    size_t out = from;
    for (size_t t = from; t < terms.size(); ++t) {
        if (out > from && terms[out - 1].value == terms[t].value)
            terms[out - 1].weight += terms[t].weight;
        else
            terms[out++] = terms[t];
    }
    terms.resize(out);
}

}  // namespace

struct SmoothStoredStencil::Impl {
    explicit Impl(const Octree& tree)
        : block(tree.nodeBlock()),
          root(tree.root()),
          depth(tree.maxDepth()),
          leafCount(uint32_t(tree.leafCount())),
          levels(size_t(tree.maxDepth()) + 1) {}

    NodeBlock block;
    RootCube root;
    int depth;
    uint32_t leafCount;
    std::vector<SymLevel> levels;
    int top = -1;  // deepest level of the last descent; -1: none
    std::array<int64_t, 3> lastQ{};
    std::array<int64_t, 3> q{};
    std::array<double, 3> units{};

    int childBits(int d) const {
        const int s = depth - d - 1;
        return int((q[0] >> s) & 1) | int((q[1] >> s) & 1) << 1 | int((q[2] >> s) & 1) << 2;
    }

    void setEmpty(SymCell& c, const SymLevel& level) const {
        c = SymCell{};
        c.first = uint32_t(level.terms.size());
    }
    void setValue(SymCell& c, SymLevel& level, uint32_t value) const {
        c = SymCell{};
        c.first = uint32_t(level.terms.size());
        c.count = 1;
        c.w = 1.0f;
        level.terms.push_back({value, 1.0});
    }
    // A node: its held value, or empty at its level.
    void setNode(SymCell& c, SymLevel& level, uint32_t node) const {
        if (block.held(node))
            setValue(c, level, leafCount + node);
        else
            setEmpty(c, level);
        c.isNode = true;
        c.node = node;
    }

    void start() {
        SymLevel& level = levels[0];
        level.terms.clear();
        level.centre = {0, 0, 0};
        for (SymCell& c : level.cells) setEmpty(c, level);
        setNode(level.cells[kCentre], level, 0);
        level.anyNode = true;
        level.anyColour = level.cells[kCentre].w != 0.0f;
    }

    // A virtual cell: the refinement of the parents around it (general_descent.cpp's refine()).
    void refine(const SymLevel& parents, const lookup::AxisChild& ax, const lookup::AxisChild& ay,
                const lookup::AxisChild& az, SymLevel& kids, SymCell& out) const {
        out = SymCell{};
        out.first = uint32_t(kids.terms.size());
        float w = 0.0f;
        for (int tz = 0; tz < az.taps; ++tz) {
            for (int ty = 0; ty < ay.taps; ++ty) {
                const float wyz = ay.tap[ty].weight * az.tap[tz].weight;
                const SymCell* row = &parents.cells[N * (ay.tap[ty].index + N * az.tap[tz].index)];
                for (int tx = 0; tx < ax.taps; ++tx) {
                    const SymCell& c = row[ax.tap[tx].index];
                    if (c.w == 0.0f) continue;
                    const float k = wyz * ax.tap[tx].weight;
                    w += k * c.w;
                    for (uint32_t t = c.first; t < c.first + c.count; ++t)
                        kids.terms.push_back({parents.terms[t].value, double(k) * parents.terms[t].weight});
                }
            }
        }
        combine(kids.terms, out.first);
        out.count = uint32_t(kids.terms.size()) - out.first;
        out.w = w;
    }

    // Level d + 1 from level d (general_descent.cpp's fullStep(); its sparse
    // steps, taken where no cell has colour, give the same answer).
    void step(const SymLevel& parents, SymLevel& kids, int d) {
        const lookup::StepTable<N>& table = lookup::stepTable<N>();
        const int bits = childBits(d);
        const int shift = depth - d - 1;
        for (int a = 0; a < 3; ++a) kids.centre[size_t(a)] = q[size_t(a)] >> shift;
        kids.terms.clear();
        const typename lookup::StepTable<N>::Kid* source = table.kid[bits];
        const lookup::AxisChild* ax = table.axis.child[bits & 1];
        const lookup::AxisChild* ay = table.axis.child[bits >> 1 & 1];
        const lookup::AxisChild* az = table.axis.child[bits >> 2 & 1];
        bool anyNode = false, anyColour = false;
        for (int k = 0; k < kCells; ++k) {
            SymCell& kid = kids.cells[k];
            const typename lookup::StepTable<N>::Kid& from = source[k];
            const SymCell& parent = parents.cells[from.parent];
            if (!parent.isNode) {
                if (parents.anyColour)
                    refine(parents, ax[from.x], ay[from.y], az[from.z], kids, kid);
                else
                    setEmpty(kid, kids);
            } else {
                const NodeHeader& h = block.nodes[parent.node];
                const int c = from.child;
                if (!(h.childMask >> c & 1u)) {
                    setEmpty(kid, kids);
                } else if (h.leafMask >> c & 1u) {
                    setValue(kid, kids, block.firstLeaf[parent.node] + rankBelow(h.leafMask, c));
                } else {
                    setNode(kid, kids, block.child(parent.node, c));
                    anyNode = true;
                }
            }
            anyColour |= kid.w != 0.0f;
        }
        kids.anyNode = anyNode;
        kids.anyColour = anyColour;
    }

    bool stencil(const std::array<double, 3>& p, std::vector<StoredWeight>& out) {
        out.clear();
        const double cells = std::ldexp(1.0, depth);
        for (int a = 0; a < 3; ++a) {
            const double u = root.cellUnits(p[size_t(a)], a, depth);
            if (!(u >= 0.0 && u <= cells)) return false;
            units[size_t(a)] = u;
            q[size_t(a)] = std::min(int64_t(u), int64_t(cells) - 1);
        }
        int d;
        if (top < 0) {
            start();
            d = 0;
        } else {
            const uint64_t diff = uint64_t(q[0] ^ lastQ[0]) | uint64_t(q[1] ^ lastQ[1]) | uint64_t(q[2] ^ lastQ[2]);
            const int bits = diff ? 64 - __builtin_clzll(diff) : 0;
            d = std::min(depth - bits, top);
        }
        top = -1;
        lastQ = q;
        for (; d < depth && levels[size_t(d)].anyNode; ++d) step(levels[size_t(d)], levels[size_t(d) + 1], d);
        top = d;

        // The finish (SamplerState::finish(), evaluateBspline()).
        const SymLevel& level = levels[size_t(d)];
        std::array<double, 3> local;
        for (int a = 0; a < 3; ++a)
            local[size_t(a)] = units[size_t(a)] * std::ldexp(1.0, d - depth) - double(level.centre[size_t(a)]);
        float k[kCells];
        lookup::stencilWeights<N>(local, k);
        float cov = 0.0f;
        for (int n = 0; n < kCells; ++n) cov += k[n] * level.cells[n].w;
        if (!(cov > 0.0f)) return false;
        for (int n = 0; n < kCells; ++n) {
            const SymCell& c = level.cells[n];
            for (uint32_t t = c.first; t < c.first + c.count; ++t)
                out.push_back({level.terms[t].value, double(k[n]) * level.terms[t].weight});
        }
        combine(out, 0);
        double sum = 0.0;
        for (const StoredWeight& t : out) sum += t.weight;
        size_t kept = 0;
        for (const StoredWeight& t : out)
            if (t.weight > 0.0) out[kept++] = {t.value, t.weight / sum};
        out.resize(kept);
        return !out.empty();
    }
};

SmoothStoredStencil::SmoothStoredStencil(const Octree& tree) : m_impl(std::make_unique<Impl>(tree)) {}
SmoothStoredStencil::~SmoothStoredStencil() = default;

bool SmoothStoredStencil::stencil(const std::array<double, 3>& p, std::vector<StoredWeight>& out) {
    return m_impl->stencil(p, out);
}

}  // namespace octex
