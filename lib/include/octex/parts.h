// Parts moved apart in texture space (paper §3.5.2, §4.3.1, §6.2; DESIGN.md §1).
//
// Surfaces closer than a cell in the rest pose share cells, and so a colour.
// octex's cure is the paper's "special rest model": texture space is the rest
// position plus a per-part translation, and layoutParts() chooses the
// translations so that no two parts' boxes come closer than a gap.
//
// The gap. A look-up at a point reads the cells around the point's cell: one
// on each side for Smooth (3×3×3), two for Quartic (5×5×5). A surface marks
// every cell it touches, so a part's leaves reach up to one cell beyond its
// box. Two boxes kPartGapCells = 4 finest cells apart so leave at least two
// empty cells between the two parts' leaves, and no look-up on one part reads
// a cell of the other.
//
// Layout. When every two boxes are already the gap apart on some axis, every
// translation is zero: a model whose parts are apart keeps its texture space.
// Otherwise the boxes, each grown by the gap, are packed into a cube, the
// smallest of the sizes tried (from the cube of their summed volume, 4% larger
// at each try) that a shelf packing fills: boxes tallest first, in layers along
// z, rows along y, side by side along x. The cube stays near the parts'
// combined volume, rather than growing as a row of parts would. Deterministic:
// the same boxes in the same order give the same translations.
#pragma once

#include <array>
#include <vector>

#include "octex/mesh.h"

namespace octex {

/// The gap between parts, in cells of the texture's finest depth (see above).
inline constexpr int kPartGapCells = 4;

/// Whether two boxes are at least `gap` apart on some axis.
bool boxesApart(const Aabb& a, const Aabb& b, double gap);

/// The translation of each box (in order) that puts every two of them at least
/// `gap` apart (see Layout above). Empty boxes keep translation zero and are
/// not packed. Precondition: gap >= 0 and finite, boxes finite.
std::vector<std::array<double, 3>> layoutParts(const std::vector<Aabb>& boxes, double gap);

}  // namespace octex
