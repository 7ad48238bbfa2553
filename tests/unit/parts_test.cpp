// layoutParts (parts.h): after the layout every two part boxes are the gap
// apart, the cube around them stays near their combined volume, parts already
// apart keep their place, and the result depends only on the boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "octex/parts.h"

namespace octex {
namespace {

Aabb box(std::array<double, 3> min, std::array<double, 3> size) {
    Aabb b;
    b.extend(min);
    b.extend({min[0] + size[0], min[1] + size[1], min[2] + size[2]});
    return b;
}

Aabb moved(const Aabb& b, const std::array<double, 3>& t) {
    Aabb m;
    m.extend({b.min[0] + t[0], b.min[1] + t[1], b.min[2] + t[2]});
    m.extend({b.max[0] + t[0], b.max[1] + t[1], b.max[2] + t[2]});
    return m;
}

// Overlapping boxes of random sizes (some flat, as a label or a visor is).
std::vector<Aabb> overlapping(uint32_t seed, size_t count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> at(-1.0, 1.0), size(0.05, 1.5);
    std::vector<Aabb> boxes;
    for (size_t n = 0; n < count; ++n)
        boxes.push_back(box({at(rng), at(rng), at(rng)}, {size(rng), size(rng), n % 3 == 0 ? 0.0 : size(rng)}));
    return boxes;
}

TEST(Parts, LaidOutBoxesAreTheGapApartAndTheirCubeStaysNearTheirVolume) {
    for (uint32_t seed = 1; seed <= 20; ++seed) {
        const double gap = 0.01 * seed;
        const std::vector<Aabb> boxes = overlapping(seed, 2 + seed % 12);
        const auto t = layoutParts(boxes, gap);
        ASSERT_EQ(t.size(), boxes.size());
        Aabb all;
        double volume = 0;
        for (size_t a = 0; a < boxes.size(); ++a) {
            const Aabb ma = moved(boxes[a], t[a]);
            all.extend(ma.min);
            all.extend(ma.max);
            const auto e = boxes[a].extent();
            volume += (e[0] + gap) * (e[1] + gap) * (e[2] + gap);
            for (size_t b = a + 1; b < boxes.size(); ++b)
                EXPECT_TRUE(boxesApart(ma, moved(boxes[b], t[b]), gap * (1 - 1e-12))) << seed << ": " << a << ", " << b;
        }
        // Not a row of parts: the largest side of the layout stays within a
        // small factor of the cube of the summed volume (or of the largest box).
        double largest = 0;
        for (const Aabb& b : boxes)
            for (double e : b.extent()) largest = std::max(largest, e + gap);
        const auto e = all.extent();
        EXPECT_LE(std::max({e[0], e[1], e[2]}), 2.5 * std::max(std::cbrt(volume), largest)) << seed;
    }
}

TEST(Parts, BoxesAlreadyApartKeepTheirPlace) {
    const std::vector<Aabb> boxes = {box({0, 0, 0}, {1, 1, 1}), box({1.25, 0, 0}, {1, 1, 1}),
                                     box({0, 0, 3}, {2, 2, 0})};
    for (const auto& t : layoutParts(boxes, 0.2)) EXPECT_EQ(t, (std::array<double, 3>{0, 0, 0}));
    // One part, or none, never moves.
    EXPECT_EQ(layoutParts({boxes[0]}, 0.5)[0], (std::array<double, 3>{0, 0, 0}));
    EXPECT_TRUE(layoutParts({}, 0.5).empty());
    // A gap wider than the space between two of them moves them.
    const auto t = layoutParts(boxes, 0.3);
    EXPECT_TRUE(boxesApart(moved(boxes[0], t[0]), moved(boxes[1], t[1]), 0.3));
}

TEST(Parts, TheLayoutDependsOnlyOnTheBoxesAndEmptyBoxesStayPut) {
    std::vector<Aabb> boxes = overlapping(7, 9);
    boxes.insert(boxes.begin() + 3, Aabb{});
    const auto first = layoutParts(boxes, 0.05), second = layoutParts(boxes, 0.05);
    EXPECT_EQ(first, second);
    EXPECT_EQ(first[3], (std::array<double, 3>{0, 0, 0}));
}

}  // namespace
}  // namespace octex
