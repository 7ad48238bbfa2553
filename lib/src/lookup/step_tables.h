// The refinement tables of a descent step: where each of the N×N×N kids comes from (look-up internal).
#pragma once

#include <cstdint>

#include "octex/refinement.h"

namespace octex::lookup {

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
    AxisChild child[2][N];          // [the point's child bit][child]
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
inline constexpr ChildSets kChildSets{};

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
    Kid kid[8][kCells];       // [bits]
    Main main[8][kMains];     // [bits]
    Next next[8][8][kMains];  // [bits][the next step's bits]
};

template <int N>
StepTable<N> makeStepTable() {
    StepTable<N> t{};
    t.axis = makeAxisTable<N>();
    constexpr int G = N / 2 + 1;
    for (int bits = 0; bits < 8; ++bits) {
        const AxisChild* a[3] = {t.axis.child[bits & 1], t.axis.child[bits >> 1 & 1], t.axis.child[bits >> 2 & 1]};
        for (int k = 0; k < StepTable<N>::kCells; ++k) {
            const int x = k % N, y = k / N % N, z = k / (N * N);
            t.kid[bits][k] = {uint8_t(a[0][x].main + N * (a[1][y].main + N * a[2][z].main)),
                              uint8_t(a[0][x].parity | a[1][y].parity << 1 | a[2][z].parity << 2), uint8_t(x),
                              uint8_t(y), uint8_t(z)};
        }
        const AxisGroup* g[3] = {t.axis.group[bits & 1], t.axis.group[bits >> 1 & 1], t.axis.group[bits >> 2 & 1]};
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

// The tables of the N×N×N descent, built on first use.
template <int N>
const StepTable<N>& stepTable() {
    static const StepTable<N> table = makeStepTable<N>();
    return table;
}

}  // namespace octex::lookup
