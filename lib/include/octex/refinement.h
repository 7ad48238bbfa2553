// The look-up's refinement rule (paper §3.4, DESIGN.md §3): the weights by
// which a cell one level down is made from the cells around its parent.
//
// A uniform B-spline of degree N-1 on a grid is the same B-spline on the grid
// twice as fine, with each fine cell's value a fixed combination of the coarse
// cells beside it (subdivision). Per axis, a fine cell takes its largest
// weight from its *main* parent (the coarse cell it lies in), the next from
// the coarse cell toward its own side, and (quartic only) the last from the
// one away from it. In three dimensions the weights multiply. The look-up
// (lookup.h) refines this way on its way down, which makes a missing child
// virtual; every tool that must reproduce what the look-up would see below a
// leaf (the adaptive merge, refining a leaf into children) uses the same
// weights, through virtualChild() (tree_edit.h).
#pragma once

namespace octex {

/// The per-axis refinement weights of the degree-(N-1) B-spline whose look-up
/// reads N×N×N cells: main parent, toward the child's side, away from it.
template <int N>
struct RefinementWeights;

/// Tri-quadratic (N = 3, the Smooth filter): 3/4 main, 1/4 toward.
template <>
struct RefinementWeights<3> {
    static constexpr int kTaps = 2;
    static constexpr float kWeight[kTaps] = {0.75f, 0.25f};
};

/// Quartic (N = 5, the Quartic filter): 10/16 main, 5/16 toward, 1/16 away.
template <>
struct RefinementWeights<5> {
    static constexpr int kTaps = 3;
    static constexpr float kWeight[kTaps] = {10.0f / 16.0f, 5.0f / 16.0f, 1.0f / 16.0f};
};

}  // namespace octex
