// Sampler: the N×N×N descent with one neighbourhood kept per level, and the nearest descent.
#include "octex/lookup.h"

#include <cmath>
#include <limits>
#include <vector>

#include "octex/refinement.h"
#include "value_decoder.h"

namespace octex {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Four floats in one vector register (GCC and Clang vector extensions): the
// channels of a cell are weighted and summed together.
typedef float Float4 __attribute__((vector_size(16)));

// One cell of a neighbourhood: premultiplied linear channels and coverage, and
// the node it is when it is one (block != nullptr).
struct Cell {
    Float4 v;
    float w;
    uint32_t node;
    const NodeBlock* block;
};

struct Tap {
    int index;
    float weight;
};

// Where child i of the next neighbourhood comes from, on one axis: its main
// parent, which child of it it is (parity), and the parents its virtual value
// refines.
struct AxisChild {
    int main, parity, taps;
    Tap tap[3];
};

// The children of one main parent on one axis: kids first..first+count-1.
struct AxisGroup {
    int main, first, count;
    unsigned parities;  // bit p: some kid of the group is child p of its main parent on this axis
};

template <int N>
struct AxisTable {
    AxisChild child[2][N];  // [the point's child bit][child]
    AxisGroup group[2][N / 2 + 1];  // [the point's child bit][main parent]
    // The kids that are main parents of the next step when the point's next
    // child bit is b: kids nextFirst[b] .. nextFirst[b] + N / 2.
    int nextFirst[2];
};

// Child indices c = x | y << 1 | z << 2 with x, y, z in the given parity sets.
struct ChildSets {
    uint8_t mask[4][4][4];
    constexpr ChildSets() : mask() {
        for (unsigned sx = 0; sx < 4; ++sx)
            for (unsigned sy = 0; sy < 4; ++sy)
                for (unsigned sz = 0; sz < 4; ++sz)
                    for (unsigned c = 0; c < 8; ++c)
                        if ((sx >> (c & 1) & 1) && (sy >> (c >> 1 & 1) & 1) && (sz >> (c >> 2) & 1))
                            mask[sx][sy][sz] = uint8_t(mask[sx][sy][sz] | 1u << c);
    }
};
constexpr ChildSets kChildSets{};

// The refinement of the degree-(N-1) B-spline per axis (refinement.h): the
// largest weight on the main parent, the next on the parent toward the
// child's side.
template <int N>
AxisTable<N> makeAxisTable() {
    constexpr int R = N / 2;
    AxisTable<N> t{};
    for (int b = 0; b < 2; ++b) {
        int g = 0;  // groups so far
        for (int i = 0; i < N; ++i) {
            const int f = b - R + i;  // the child's index relative to twice the parent centre
            const int parity = f & 1;
            const int main = (f - parity) / 2 + R;
            const int toward = parity ? 1 : -1;
            AxisChild& a = t.child[b][i];
            a.main = main;
            a.parity = parity;
            using Weights = RefinementWeights<N>;
            const int parents[3] = {main, main + toward, main - toward};
            a.taps = Weights::kTaps;
            for (int k = 0; k < Weights::kTaps; ++k) a.tap[k] = {parents[k], Weights::kWeight[k]};
            // Kids of one main parent are consecutive.
            if (i == 0 || t.group[b][g - 1].main != main)
                t.group[b][g++] = {main, i, 1, 0u};
            else
                ++t.group[b][g - 1].count;
            t.group[b][g - 1].parities |= 1u << parity;
        }
        // The next step's main parents are the kids its groups name: N/2 + 1 of them.
        t.nextFirst[b] = t.group[b][0].main;
    }
    return t;
}

// The same per step, flattened over the N×N×N kids for each of the 8 ways the
// point's child bits can fall: loops of fixed length with no nesting.
template <int N>
struct StepTable {
    static constexpr int kCells = N * N * N;
    static constexpr int kMains = (N / 2 + 1) * (N / 2 + 1) * (N / 2 + 1);
    struct Kid {
        uint8_t parent, child;  // the main parent (a cell of the level above) and which child
        uint8_t x, y, z;        // the kid's position, for its virtual value
    };
    struct Main {
        uint8_t parent, kids;  // a main parent and the mask of its children among the kids
    };
    struct Next {
        uint8_t kid, parent, child;  // a main parent of the next step, and where it comes from
    };
    AxisTable<N> axis;
    Kid kid[8][kCells];        // [bits]
    Main main[8][kMains];      // [bits]
    Next next[8][8][kMains];   // [bits][the next step's bits]
};

template <int N>
StepTable<N> makeStepTable() {
    StepTable<N> t{};
    t.axis = makeAxisTable<N>();
    constexpr int G = N / 2 + 1;
    for (int bits = 0; bits < 8; ++bits) {
        const AxisChild* a[3] = {t.axis.child[bits & 1], t.axis.child[bits >> 1 & 1],
                                 t.axis.child[bits >> 2 & 1]};
        for (int k = 0; k < StepTable<N>::kCells; ++k) {
            const int x = k % N, y = k / N % N, z = k / (N * N);
            t.kid[bits][k] = {uint8_t(a[0][x].main + N * (a[1][y].main + N * a[2][z].main)),
                              uint8_t(a[0][x].parity | a[1][y].parity << 1 | a[2][z].parity << 2),
                              uint8_t(x), uint8_t(y), uint8_t(z)};
        }
        const AxisGroup* g[3] = {t.axis.group[bits & 1], t.axis.group[bits >> 1 & 1],
                                 t.axis.group[bits >> 2 & 1]};
        for (int m = 0; m < StepTable<N>::kMains; ++m) {
            const AxisGroup &gx = g[0][m % G], &gy = g[1][m / G % G], &gz = g[2][m / (G * G)];
            t.main[bits][m] = {uint8_t(gx.main + N * (gy.main + N * gz.main)),
                               kChildSets.mask[gx.parities][gy.parities][gz.parities]};
        }
        for (int next = 0; next < 8; ++next) {
            const int f[3] = {t.axis.nextFirst[next & 1], t.axis.nextFirst[next >> 1 & 1],
                              t.axis.nextFirst[next >> 2 & 1]};
            for (int m = 0; m < StepTable<N>::kMains; ++m) {
                const int kid = (f[0] + m % G) + N * ((f[1] + m / G % G) + N * (f[2] + m / (G * G)));
                t.next[bits][next][m] = {uint8_t(kid), t.kid[bits][kid].parent, t.kid[bits][kid].child};
            }
        }
    }
    return t;
}

// The uniform B-spline basis of degree N-1 on the cell holding the point, at
// local coordinate t in [0, 1], for the N cells around it.
void basis(int n, double t, float* w) {
    if (n == 3) {
        const double s = 1.0 - t;
        w[0] = float(0.5 * s * s);
        w[1] = float(0.75 - (t - 0.5) * (t - 0.5));
        w[2] = float(0.5 * t * t);
        return;
    }
    const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, s = 1.0 - t;
    w[0] = float(s * s * s * s / 24.0);
    w[1] = float((-4.0 * t4 + 12.0 * t3 - 6.0 * t2 - 12.0 * t + 11.0) / 24.0);
    w[2] = float((6.0 * t4 - 12.0 * t3 - 6.0 * t2 + 12.0 * t + 11.0) / 24.0);
    w[3] = float((-4.0 * t4 + 4.0 * t3 + 6.0 * t2 + 4.0 * t + 1.0) / 24.0);
    w[4] = float(t4 / 24.0);
}

template <int N>
struct Level {
    std::array<int64_t, 3> centre;
    bool anyNode;    // some cell the descent goes on from is a node
    bool anyColour;  // some cell has coverage: virtual cells below may too
    // No cell has colour, and only the next step's main parents were built
    // (the other cells are empty or nodes without held values, and stale).
    bool sparse;
    Cell cells[N * N * N];
};

// The neighbourhoods of the last descent, one per level.
template <int N>
struct Stack {
    std::vector<Level<N>> levels;
    int top = -1;  // deepest level built by the last descent; -1: none
    std::array<int64_t, 3> q{};  // the cell of that descent's point at the texture's depth
};

struct PathNode {
    const NodeBlock* block;
    uint32_t node;
};

// The descent of a texture whose leaves are all at one depth D and whose nodes
// hold no values: no level above D has colour, so the look-up needs only the
// nodes at depth D - 1 that hold the N×N×N cells around the point, and the
// nodes above them: at most 3 per axis per level (the ancestors of those
// nodes), not a neighbourhood per level. Same cells, same B-spline, same bits
// as the general descent.
struct AncestorBox {
    std::array<int64_t, 3> lo;  // the box's first cell per axis at its level
    std::array<int, 3> size;    // cells per axis, 1..3
    PathNode cells[27];         // x fastest, stride 3: the node, or no block where empty
};

template <int N>
struct UniformStack {
    std::vector<AncestorBox> boxes;  // levels 0..D-1
    int top = -1;                    // deepest box built for the last point; -1: none
    std::array<int64_t, 3> lo{}, hi{};  // that point's nodes at depth D - 1, per axis
    bool haveLeafLevel = false;
    int current = 0;      // which of `leaves` is the last point's
    Level<N> leaves[2];   // the N×N×N cells at depth D (.centre: the point's cell there)
};

}  // namespace

struct Sampler::Impl {
    explicit Impl(const TextureAccess& texture)
        : info(texture.info()), session(texture.newSession()), decoder(info.layout),
          depth(info.maxDepth),
          uniform(info.leafDepth >= 1 && info.leafDepth <= info.maxDepth && !info.hasHeldValues) {
        for (int k = 0; k <= kMaxDepth; ++k) unitScale[size_t(k)] = std::ldexp(1.0, -k);
    }

    TextureInfo info;
    std::unique_ptr<NodeSession> session;
    ValueDecoder decoder;
    int depth;                       // the texture's max depth: q is in cells of this depth
    bool uniform;                    // leaves at one depth, no held values: uniformLookup()
    std::array<int64_t, 3> q{};      // the point's cell at `depth`
    std::array<double, 3> units{};   // the point in cells of `depth`
    Stack<3> smooth;
    Stack<5> quartic;
    UniformStack<3> uniformSmooth;
    UniformStack<5> uniformQuartic;
    std::vector<PathNode> path;  // nearest: the nodes of its last descent
    int pathTop = -1;
    std::array<int64_t, 3> pathQ{};  // the cell of its point at the texture's depth
    SamplerStats stats;
    Status failure;                                  // why interiorChild() failed
    std::array<double, kMaxDepth + 1> unitScale{};  // 2^-k


    // What lastStencil() reports, built on demand.
    const Cell* stencilCells = nullptr;
    int stencilSize = 0, stencilDepth = 0;
    std::array<int64_t, 3> stencilCentre{};
    std::array<double, 3> stencilLocal{};
    mutable Stencil stencil;
    mutable bool stencilStale = true;

    void forget() {
        smooth.top = quartic.top = pathTop = -1;
        uniformSmooth.top = uniformQuartic.top = -1;
        uniformSmooth.haveLeafLevel = uniformQuartic.haveLeafLevel = false;
        stencilCells = nullptr;
        stencilSize = 0;
        stencilStale = true;
    }

    // Levels 0..shared hold the same cells for this point as for the one whose
    // cell at the texture's depth was `last`.
    int sharedDepth(const std::array<int64_t, 3>& last) const {
        const uint64_t diff = uint64_t(q[0] ^ last[0]) | uint64_t(q[1] ^ last[1]) |
                              uint64_t(q[2] ^ last[2]);
        const int bits = diff ? 64 - __builtin_clzll(diff) : 0;
        return depth - bits;
    }

    int childBits(int d) const {
        const int s = depth - d - 1;
        return int((q[0] >> s) & 1) | int((q[1] >> s) & 1) << 1 | int((q[2] >> s) & 1) << 2;
    }

    void setLeaf(Cell& c, const uint8_t* value) const {
        float decoded[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // the channels a layout lacks stay 0
        decoder.decode(value, decoded);
        c.v = Float4{decoded[0], decoded[1], decoded[2], decoded[3]};
        c.w = 1.0f;
        c.block = nullptr;
    }
    static void setEmpty(Cell& c) {
        c.v = Float4{0.0f, 0.0f, 0.0f, 0.0f};
        c.w = 0.0f;
        c.block = nullptr;
    }
    // A node: its held value at its level, or empty there when it has none.
    void setNode(Cell& c, const NodeBlock* block, uint32_t node) const {
        const uint8_t* held = block->heldValues ? block->held(node) : nullptr;
        if (held)
            setLeaf(c, held);
        else
            setEmpty(c);
        c.block = block;
        c.node = node;
    }

    // The node of interior child `child` of node `parent` at depth d, into
    // `out`; false with `failure` set when its block cannot be loaded.
    __attribute__((always_inline)) bool interiorChild(const NodeBlock* block, uint32_t parent,
                                                      int child, int d, PathNode& out) {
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

    template <int N>
    void startLevel(Level<N>& level) {
        constexpr int R = N / 2;
        level.centre = {0, 0, 0};
        for (Cell& c : level.cells) setEmpty(c);
        Cell& root = level.cells[R + N * (R + N * R)];
        setNode(root, &session->top(), 0);
        level.anyNode = true;
        level.anyColour = root.w != 0.0f;
        level.sparse = false;
    }

    template <int N>
    static const StepTable<N>& stepTable() {
        static const StepTable<N> table = makeStepTable<N>();
        return table;
    }

    // Builds level d + 1 from level d around the point; false with `failure`
    // set when a block cannot be loaded.
    template <int N>
    bool step(const Level<N>& parents, Level<N>& kids, int d) {
        const StepTable<N>& table = stepTable<N>();
        const int bits = childBits(d);
        const int shift = depth - d - 1;
        for (int a = 0; a < 3; ++a) kids.centre[size_t(a)] = q[size_t(a)] >> shift;
        if (!parents.anyColour) {
            bool colour;
            if (!kidsHaveColour(table.main[bits], parents, d, colour)) return false;
            if (!colour) return sparseStep(table, bits, parents, kids, d);
        }
        return fullStep(table, bits, parents, kids, d);
    }

    // Whether a kid of level d + 1 is a leaf or a node with a held value,
    // given that level d has no colour (so virtual kids have none).
    template <int N>
    bool kidsHaveColour(const typename StepTable<N>::Main* mains, const Level<N>& parents, int d,
                        bool& colour) {
        colour = true;
        for (int m = 0; m < StepTable<N>::kMains; ++m) {
            const Cell& parent = parents.cells[mains[m].parent];
            if (!parent.block) continue;
            const NodeHeader& h = parent.block->nodes[parent.node];
            if (h.leafMask & mains[m].kids) return true;
            if (!info.hasHeldValues) continue;
            const uint8_t interior = h.interiorMask() & mains[m].kids;
            for (int c = 0; c < 8; ++c) {
                if (!(interior >> c & 1u)) continue;
                PathNode child;
                if (!interiorChild(parent.block, parent.node, c, d, child)) return false;
                if (child.block->nodes[child.node].hasHeld()) return true;
            }
        }
        colour = false;
        return true;
    }

    // Level d + 1 without colour: only the main parents of the next step.
    template <int N>
    bool sparseStep(const StepTable<N>& table, int bits, const Level<N>& parents, Level<N>& kids,
                    int d) {
        kids.sparse = true;
        kids.anyColour = false;
        kids.anyNode = false;
        if (d + 1 >= depth) return true;  // the last level: nothing below
        const typename StepTable<N>::Next* next = table.next[bits][childBits(d + 1)];
        bool anyNode = false;
        for (int m = 0; m < StepTable<N>::kMains; ++m) {
            Cell& kid = kids.cells[next[m].kid];  // only its node matters in a sparse level
            const Cell& parent = parents.cells[next[m].parent];
            const int c = next[m].child;
            kid.block = nullptr;
            if (!parent.block || !(parent.block->nodes[parent.node].interiorMask() >> c & 1u)) continue;
            PathNode child;
            if (!interiorChild(parent.block, parent.node, c, d, child)) return false;
            kid.block = child.block;
            kid.node = child.node;
            anyNode = true;
        }
        kids.anyNode = anyNode;
        return true;
    }

    // Builds every cell of level d + 1: a node's kids are its children, other
    // kids virtual cells.
    template <int N>
    bool fullStep(const StepTable<N>& table, int bits, const Level<N>& parents, Level<N>& kids,
                  int d) {
        const typename StepTable<N>::Kid* source = table.kid[bits];
        const AxisChild* ax = table.axis.child[bits & 1];
        const AxisChild* ay = table.axis.child[bits >> 1 & 1];
        const AxisChild* az = table.axis.child[bits >> 2 & 1];
        bool anyNode = false, anyColour = false;
        for (int k = 0; k < StepTable<N>::kCells; ++k) {
            Cell& kid = kids.cells[k];
            const typename StepTable<N>::Kid& from = source[k];
            const Cell& parent = parents.cells[from.parent];
            if (!parent.block) {
                if (parents.anyColour)
                    refine(parents, ax[from.x], ay[from.y], az[from.z], kid);
                else
                    setEmpty(kid);
            } else {
                const NodeHeader& h = parent.block->nodes[parent.node];
                const int c = from.child;
                if (!(h.childMask >> c & 1u)) {
                    setEmpty(kid);
                } else if (h.leafMask >> c & 1u) {
                    setLeaf(kid, parent.block->leaf(parent.node, c));
                } else {
                    PathNode child;
                    if (!interiorChild(parent.block, parent.node, c, d, child)) return false;
                    setNode(kid, child.block, child.node);
                    anyNode = true;
                }
            }
            anyColour |= kid.w != 0.0f;
        }
        kids.anyNode = anyNode;
        kids.anyColour = anyColour;
        kids.sparse = false;
        return true;
    }

    // A virtual cell: the refinement of the parents around it.
    template <int N>
    static void refine(const Level<N>& parents, const AxisChild& ax, const AxisChild& ay,
                       const AxisChild& az, Cell& out) {
        Float4 v = {0.0f, 0.0f, 0.0f, 0.0f};
        float w = 0.0f;
        for (int tz = 0; tz < az.taps; ++tz) {
            for (int ty = 0; ty < ay.taps; ++ty) {
                const float wyz = ay.tap[ty].weight * az.tap[tz].weight;
                const Cell* row = &parents.cells[N * (ay.tap[ty].index + N * az.tap[tz].index)];
                for (int tx = 0; tx < ax.taps; ++tx) {
                    const Cell& s = row[ax.tap[tx].index];
                    if (s.w == 0.0f) continue;  // empty: contributes nothing (its colour is 0 too)
                    const float k = wyz * ax.tap[tx].weight;
                    v += k * s.v;
                    w += k * s.w;
                }
            }
        }
        out.v = v;
        out.w = w;
        out.block = nullptr;
    }

    template <int N>
    Status smoothLookup(Stack<N>& st, float* out) {
        if (st.levels.empty()) st.levels.resize(size_t(depth) + 1);
        int d;
        if (st.top < 0) {
            startLevel(st.levels[0]);
            d = 0;
            ++stats.levelsComputed;
        } else {
            const int shared = sharedDepth(st.q);
            d = std::min(shared, st.top);
            // A sparse level kept only the main parents toward the last point's
            // next cell; where the next cell differs, rebuild it.
            if (d == shared && shared < depth && st.levels[size_t(d)].sparse) --d;
            stats.levelsReused += uint64_t(d) + 1;
        }
        st.top = -1;  // until the descent below completes
        st.q = q;
        for (; d < depth && st.levels[size_t(d)].anyNode; ++d) {
            if (!step(st.levels[size_t(d)], st.levels[size_t(d) + 1], d)) return failure;
            ++stats.levelsComputed;
        }
        st.top = d;

        const Level<N>& level = st.levels[size_t(d)];
        if (level.sparse) {  // no colour anywhere in the neighbourhood
            for (int ch = 0; ch < decoder.channels(); ++ch) out[ch] = kNaN;
            stencilCells = nullptr;
            stencilSize = N;
            stencilDepth = d;
            stencilCentre = level.centre;
            stencilStale = true;
            return Status::ok();
        }
        evaluate(level, d, out);
        return Status::ok();
    }

    // The B-spline over the N×N×N cells of a level at depth d, and the stencil.
    template <int N>
    void evaluate(const Level<N>& level, int d, float* out) {
        std::array<double, 3> local;
        float w[3][N];
        for (int a = 0; a < 3; ++a) {
            // Scaling by a power of two is exact: the same units as cellUnits at depth d.
            local[size_t(a)] = units[size_t(a)] * unitScale[size_t(depth - d)] - double(level.centre[size_t(a)]);
            basis(N, local[size_t(a)], w[a]);
        }
        // Four channels side by side (one vector operation), then the coverage;
        // an empty cell adds zeros.
        Float4 v = {0.0f, 0.0f, 0.0f, 0.0f};
        float cov = 0.0f;
        const Cell* c = level.cells;
        for (int iz = 0; iz < N; ++iz) {
            for (int iy = 0; iy < N; ++iy) {
                const float wyz = w[1][iy] * w[2][iz];
                for (int ix = 0; ix < N; ++ix, ++c) {
                    const float k = wyz * w[0][ix];
                    v += k * c->v;
                    cov += k * c->w;
                }
            }
        }
        for (int ch = 0; ch < decoder.channels(); ++ch) out[ch] = cov > 0.0f ? v[ch] / cov : kNaN;

        stencilCells = level.cells;
        stencilSize = N;
        stencilDepth = d;
        stencilCentre = level.centre;
        stencilLocal = local;
        stencilStale = true;
    }

    // The look-up of a texture whose leaves are all at depth D = info.leafDepth
    // and whose nodes hold no values (see AncestorBox).
    template <int N>
    Status uniformLookup(UniformStack<N>& st, float* out) {
        constexpr int R = N / 2;
        const int leafDepth = info.leafDepth;
        const int top = leafDepth - 1;  // the level of the nodes holding the cells
        if (st.boxes.empty()) st.boxes.resize(size_t(leafDepth));
        std::array<int64_t, 3> centre, lo, hi;
        for (int a = 0; a < 3; ++a) {
            centre[size_t(a)] = q[size_t(a)] >> (depth - leafDepth);
            lo[size_t(a)] = (centre[size_t(a)] - R) >> 1;  // arithmetic: -1 stays outside
            hi[size_t(a)] = (centre[size_t(a)] + R) >> 1;
        }
        int d;
        if (st.top < 0) {
            d = -1;
        } else {
            const uint64_t diff = uint64_t(lo[0] ^ st.lo[0]) | uint64_t(lo[1] ^ st.lo[1]) |
                                  uint64_t(lo[2] ^ st.lo[2]) | uint64_t(hi[0] ^ st.hi[0]) |
                                  uint64_t(hi[1] ^ st.hi[1]) | uint64_t(hi[2] ^ st.hi[2]);
            const int bits = diff ? 64 - __builtin_clzll(diff) : 0;
            d = std::max(std::min(top - bits, st.top), -1);  // boxes 0..d are the same
        }
        stats.levelsReused += uint64_t(d + 1);
        st.top = -1;
        st.lo = lo;
        st.hi = hi;
        for (; d < top; ++d) {
            AncestorBox& box = st.boxes[size_t(d + 1)];
            const int shift = top - (d + 1);
            for (int a = 0; a < 3; ++a) {
                box.lo[size_t(a)] = lo[size_t(a)] >> shift;
                box.size[size_t(a)] = int((hi[size_t(a)] >> shift) - box.lo[size_t(a)]) + 1;
            }
            if (d < 0) {
                for (PathNode& c : box.cells) c.block = nullptr;
                const int64_t* l = box.lo.data();
                if (l[0] <= 0 && l[1] <= 0 && l[2] <= 0 && l[0] + box.size[0] > 0 &&
                    l[1] + box.size[1] > 0 && l[2] + box.size[2] > 0)
                    box.cells[-l[0] + 3 * (-l[1] + 3 * -l[2])] = {&session->top(), 0};
            } else if (!boxStep(st.boxes[size_t(d)], box, d)) {
                return failure;
            }
            ++stats.levelsComputed;
        }
        st.top = top;

        if (!st.haveLeafLevel || centre != st.leaves[st.current].centre) {
            // Cells the last point's neighbourhood also holds are copied from it.
            const Level<N>* last = st.haveLeafLevel ? &st.leaves[st.current] : nullptr;
            if (!leafLevel<N>(st.boxes[size_t(top)], centre, last, st.leaves[1 - st.current], top))
                return failure;
            st.current = 1 - st.current;
            st.haveLeafLevel = true;
        }
        evaluate(st.leaves[st.current], leafDepth, out);
        return Status::ok();
    }

    // Cell `cell` of the box below `parents`: child c of the parent in `slot`.
    __attribute__((always_inline)) bool boxChild(const AncestorBox& parents, int slot, int c, int d,
                                                 PathNode& cell) {
        const PathNode& parent = parents.cells[slot];
        cell.block = nullptr;
        if (!parent.block) return true;
        const NodeHeader& h = parent.block->nodes[parent.node];
        if (!(h.childMask >> c & 1u)) return true;
        if (h.leafMask >> c & 1u) {
            failure = invalidData("a leaf at depth " + std::to_string(d + 1) + " above the texture's leaf depth " +
                                  std::to_string(info.leafDepth));
            return false;
        }
        return interiorChild(parent.block, parent.node, c, d, cell);
    }

    // The box one level down: each cell the child of its parent in `parents`.
    // Per axis, cell x is child (b + x) & 1 of parent (b + x) >> 1 of the
    // parents' box, b being the parity of the box's first cell.
    bool boxStep(const AncestorBox& parents, AncestorBox& box, int d) {
        const int bx = int(box.lo[0] & 1), by = int(box.lo[1] & 1), bz = int(box.lo[2] & 1);
        if ((box.size[0] | box.size[1] | box.size[2]) == 1)  // one cell: one path (most levels)
            return boxChild(parents, 0, bx | by << 1 | bz << 2, d, box.cells[0]);
        for (int z = 0; z < box.size[2]; ++z) {
            for (int y = 0; y < box.size[1]; ++y) {
                const int row = 3 * ((by + y) >> 1) + 9 * ((bz + z) >> 1);
                const int rowBits = ((by + y) & 1) << 1 | ((bz + z) & 1) << 2;
                for (int x = 0; x < box.size[0]; ++x) {
                    if (!boxChild(parents, row + ((bx + x) >> 1), ((bx + x) & 1) | rowBits, d,
                                  box.cells[x + 3 * y + 9 * z]))
                        return false;
                }
            }
        }
        return true;
    }

    // The N×N×N cells at the leaf depth around `centre`, from the nodes above them.
    template <int N>
    bool leafLevel(const AncestorBox& parents, const std::array<int64_t, 3>& centre, const Level<N>* last,
                   Level<N>& level, int d) {
        constexpr int R = N / 2;
        level.centre = centre;
        level.sparse = false;
        level.anyNode = false;
        // The parents' masks and first leaves, read once each.
        struct Parent {
            uint8_t childMask, leafMask;
            const uint8_t* leaves;  // its first leaf value
        } parent[27];
        for (int z = 0; z < parents.size[2]; ++z)
            for (int y = 0; y < parents.size[1]; ++y)
                for (int x = 0; x < parents.size[0]; ++x) {
                    const int slot = x + 3 * y + 9 * z;
                    const PathNode& p = parents.cells[slot];
                    if (!p.block) {
                        parent[slot] = {0, 0, nullptr};
                        continue;
                    }
                    const NodeHeader& h = p.block->nodes[p.node];
                    if (h.interiorMask()) {
                        failure = invalidData("a node at depth " + std::to_string(d + 1) +
                                              ", the texture's leaf depth");
                        return false;
                    }
                    parent[slot] = {h.childMask, h.leafMask,
                                    p.block->leafValues + size_t(p.block->firstLeaf[p.node]) * p.block->bytesPerValue};
                }
        const size_t bytesPerValue = info.layout.bytesPerValue();
        // Per axis, kid x is child (b + x) & 1 of parent (b + x) >> 1 in the box,
        // b being the parity of the first kid.
        // `from`: where kid x sits in the last point's neighbourhood, or -1.
        int slot[3][N], bit[3][N], from[3][N];
        for (int a = 0; a < 3; ++a) {
            const int b = int((centre[size_t(a)] - R) & 1);
            const int64_t shift = last ? centre[size_t(a)] - last->centre[size_t(a)] : int64_t(N);
            for (int x = 0; x < N; ++x) {
                slot[a][x] = (b + x) >> 1;
                bit[a][x] = (b + x) & 1;
                from[a][x] = x + shift >= 0 && x + shift < N ? int(x + shift) : -1;
            }
        }
        Cell* kid = level.cells;
        for (int z = 0; z < N; ++z) {
            for (int y = 0; y < N; ++y) {
                const int row = 3 * slot[1][y] + 9 * slot[2][z];
                const int rowBits = bit[1][y] << 1 | bit[2][z] << 2;
                const int lastRow = from[1][y] < 0 || from[2][z] < 0 ? -1 : N * (from[1][y] + N * from[2][z]);
                for (int x = 0; x < N; ++x, ++kid) {
                    if (lastRow >= 0 && from[0][x] >= 0) {
                        *kid = last->cells[lastRow + from[0][x]];
                        continue;
                    }
                    const Parent& p = parent[row + slot[0][x]];
                    const int c = bit[0][x] | rowBits;
                    if (!(p.leafMask >> c & 1u)) {
                        setEmpty(*kid);
                        continue;
                    }
                    setLeaf(*kid, p.leaves + rankBelow(p.leafMask, c) * bytesPerValue);
                }
            }
        }
        return true;
    }

    Status nearestLookup(float* out) {
        if (path.empty()) path.resize(size_t(depth) + 1);
        int d;
        if (pathTop < 0) {
            path[0] = {&session->top(), 0};
            d = 0;
        } else {
            d = std::min(sharedDepth(pathQ), pathTop);
        }
        pathTop = -1;
        pathQ = q;
        for (;; ++d) {
            if (d >= depth) return invalidData("a node at the maximum depth " + std::to_string(depth));
            const PathNode& at = path[size_t(d)];
            const NodeHeader& h = at.block->nodes[at.node];
            const int c = childBits(d);
            if (!(h.childMask >> c & 1u)) {
                for (int ch = 0; ch < decoder.channels(); ++ch) out[ch] = kNaN;
                break;
            }
            if (h.leafMask >> c & 1u) {
                decoder.decode(at.block->leaf(at.node, c), out);
                break;
            }
            if (!interiorChild(at.block, at.node, c, d, path[size_t(d) + 1])) return failure;
        }
        pathTop = d;
        return Status::ok();
    }

    Status sample(const std::array<double, 3>& p, Filter filter, float* out) {
        ++stats.lookups;
        if (session->heldBlocks() > kMaxHeldBlocks) {
            forget();
            session->release();
        }
        const double cells = unitScale[0] / unitScale[size_t(depth)];
        for (int a = 0; a < 3; ++a) {
            const double u = info.root.cellUnits(p[size_t(a)], a, depth);
            if (!(u >= 0.0 && u <= cells)) {  // outside the cube, or NaN
                for (int ch = 0; ch < decoder.channels(); ++ch) out[ch] = kNaN;
                return Status::ok();
            }
            units[size_t(a)] = u;
            q[size_t(a)] = std::min(int64_t(u), int64_t(cells) - 1);  // closed at the far faces
        }
        Status s;
        switch (filter) {
            case Filter::Nearest: s = nearestLookup(out); break;
            case Filter::Smooth:
                s = uniform ? uniformLookup(uniformSmooth, out) : smoothLookup(smooth, out);
                break;
            case Filter::Quartic:
                s = uniform ? uniformLookup(uniformQuartic, out) : smoothLookup(quartic, out);
                break;
            default: s = invalidArgument("unknown filter " + std::to_string(int(filter)));
        }
        if (!s) {
            forget();
            return s;
        }
        return s;
    }

    const Stencil& buildStencil() const {
        if (!stencilStale) return stencil;
        stencilStale = false;
        const size_t cells = size_t(stencilSize) * size_t(stencilSize) * size_t(stencilSize);
        stencil.size = stencilSize;
        stencil.depth = stencilDepth;
        stencil.centre = stencilCentre;
        stencil.local = stencilLocal;
        stencil.premultiplied.resize(cells);
        stencil.coverage.resize(cells);
        for (size_t n = 0; n < cells; ++n) {  // no cells kept: a neighbourhood without colour
            for (int ch = 0; ch < 4; ++ch)
                stencil.premultiplied[n][size_t(ch)] = stencilCells ? stencilCells[n].v[ch] : 0.0f;
            stencil.coverage[n] = stencilCells ? stencilCells[n].w : 0.0f;
        }
        return stencil;
    }
};

Sampler::Sampler(const TextureAccess& texture) : m_impl(std::make_unique<Impl>(texture)) {}
Sampler::~Sampler() = default;

const TextureInfo& Sampler::info() const { return m_impl->info; }

Status Sampler::sample(const std::array<double, 3>& p, Filter filter, float* out) {
    return m_impl->sample(p, filter, out);
}

const Stencil& Sampler::lastStencil() const { return m_impl->buildStencil(); }

void Sampler::reset() {
    m_impl->forget();
    m_impl->session->release();
}

const SamplerStats& Sampler::stats() const { return m_impl->stats; }

}  // namespace octex
