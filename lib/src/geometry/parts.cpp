// layoutParts: part boxes moved apart by a shelf packing into the smallest cube tried that holds them.
#include "octex/parts.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace octex {

bool boxesApart(const Aabb& a, const Aabb& b, double gap) {
    for (size_t axis = 0; axis < 3; ++axis)
        if (b.min[axis] - a.max[axis] >= gap || a.min[axis] - b.max[axis] >= gap) return true;
    return false;
}

namespace {

using Vec3 = std::array<double, 3>;

// Where each box (grown by the gap) goes in a cube of edge `side`, by index
// into `sizes`; nothing when the shelves overflow the cube.
std::optional<std::vector<Vec3>> shelfPack(const std::vector<Vec3>& sizes, const std::vector<size_t>& order,
                                           double side) {
    std::vector<Vec3> at(sizes.size());
    double x = 0, y = 0, z = 0, rowDepth = 0, layerHeight = 0;
    for (size_t b : order) {
        const Vec3& s = sizes[b];
        if (s[0] > side || s[1] > side || s[2] > side) return std::nullopt;
        if (x + s[0] > side) {  // a new row
            y += rowDepth;
            x = rowDepth = 0;
        }
        if (y + s[1] > side) {  // a new layer
            z += layerHeight;
            x = y = rowDepth = layerHeight = 0;
        }
        if (z + s[2] > side) return std::nullopt;
        at[b] = {x, y, z};
        x += s[0];
        rowDepth = std::max(rowDepth, s[1]);
        layerHeight = std::max(layerHeight, s[2]);
    }
    return at;
}

}  // namespace

std::vector<Vec3> layoutParts(const std::vector<Aabb>& boxes, double gap) {
    std::vector<Vec3> translations(boxes.size(), Vec3{0, 0, 0});
    std::vector<size_t> order;
    for (size_t b = 0; b < boxes.size(); ++b)
        if (!boxes[b].empty()) order.push_back(b);
    bool apart = true;
    for (size_t a = 0; a < order.size() && apart; ++a)
        for (size_t b = a + 1; b < order.size() && apart; ++b)
            apart = boxesApart(boxes[order[a]], boxes[order[b]], gap);
    if (apart) return translations;

    std::vector<Vec3> sizes(boxes.size(), Vec3{0, 0, 0});
    Aabb all;
    double volume = 0, largest = 0;
    for (size_t b : order) {
        const Vec3 e = boxes[b].extent();
        for (size_t axis = 0; axis < 3; ++axis) {
            sizes[b][axis] = e[axis] + gap;
            largest = std::max(largest, sizes[b][axis]);
        }
        volume += sizes[b][0] * sizes[b][1] * sizes[b][2];
        all.extend(boxes[b].min);
        all.extend(boxes[b].max);
    }
    // Tallest first (then deepest, widest; ties by index): each layer's height
    // is its first box's, each row's depth is close to its first box's.
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return std::array<double, 3>{sizes[a][2], sizes[a][1], sizes[a][0]} >
               std::array<double, 3>{sizes[b][2], sizes[b][1], sizes[b][0]};
    });
    // Every box in one row along x always fits a cube of the summed widths.
    double side = std::max(std::cbrt(volume), largest);
    std::optional<std::vector<Vec3>> at;
    while (!(at = shelfPack(sizes, order, side))) side *= 1.04;
    for (size_t b : order)
        for (size_t axis = 0; axis < 3; ++axis)
            translations[b][axis] = all.min[axis] + (*at)[b][axis] - boxes[b].min[axis];
    return translations;
}

}  // namespace octex
