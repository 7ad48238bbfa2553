// Atlas packing: hulls and their smallest rectangles, footprints with gutters,
// bitmap placement, the density and size searches (atlas_pack.h).
#include "octex/atlas_pack.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "texel_raster.h"

namespace octex {

namespace {

using Point = std::array<double, 2>;
constexpr double kPi = 3.14159265358979323846;
/// Footprints are grown by this many texels, so that rounding in the final
/// translation never moves a triangle onto a texel its footprint lacks.

// The automatic size is bisected until the sizes that fit and fail are
// within 1 / kSizeTolerance of it (or 4 texels).
constexpr uint32_t kSizeTolerance = 128;

// A skyline drop tries every width / kSkylineSteps columns first.
constexpr uint32_t kSkylineSteps = 8;

// Charts whose mask (footprint and gutter) spans more texels than this are
// placed on the skyline, the others first-fit (atlas_pack.h).
constexpr uint64_t kLargeMaskTexels = 112 * 112;
// Masks up to this many texels get the outer squares (Mask::squares): every
// one first fit can place, in any of its four turns.
constexpr uint64_t kOuterSquaresTexels = 4 * kLargeMaskTexels;

constexpr uint32_t kLargestEdge = 65536;
/// The density search stops when the densities that fit and fail are this close (relative).
constexpr double kDensityTolerance = 1.0 / 256.0;

double turn(const Point& o, const Point& a, const Point& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Counter-clockwise, without collinear points (Andrew's monotone chain).
std::vector<Point> convexHull(std::vector<Point> points) {
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    std::vector<Point> hull(2 * points.size());
    size_t k = 0;
    for (const Point& p : points) {
        while (k >= 2 && turn(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
        hull[k++] = p;
    }
    const size_t lower = k + 1;
    for (size_t i = points.size() - 1; i-- > 0;) {
        while (k >= lower && turn(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

// The angle that turns the smallest-area rectangle around a counter-clockwise
// hull to the axes (rotating calipers: one side on each hull edge in turn, the
// three other sides' supporting vertices advancing with it).
double smallestRectangleRotation(const std::vector<Point>& hull) {
    const size_t n = hull.size();
    if (n < 2) return 0.0;
    const auto next = [n](size_t i) { return (i + 1) % n; };
    const auto along = [&](const Point& e, size_t j) { return e[0] * hull[j][0] + e[1] * hull[j][1]; };
    const auto across = [&](const Point& e, size_t j) { return e[0] * hull[j][1] - e[1] * hull[j][0]; };
    size_t far = 0, ahead = 0, behind = 0;
    double bestArea = std::numeric_limits<double>::infinity(), bestAngle = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const Point& a = hull[i];
        const Point& b = hull[next(i)];
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        const Point e{{(b[0] - a[0]) / len, (b[1] - a[1]) / len}};
        if (i == 0) {
            for (size_t j = 1; j < n; ++j) {
                if (across(e, j) > across(e, far)) far = j;
                if (along(e, j) > along(e, ahead)) ahead = j;
                if (along(e, j) < along(e, behind)) behind = j;
            }
        } else {
            while (across(e, next(far)) > across(e, far)) far = next(far);
            while (along(e, next(ahead)) > along(e, ahead)) ahead = next(ahead);
            while (along(e, next(behind)) < along(e, behind)) behind = next(behind);
        }
        const double area = (along(e, ahead) - along(e, behind)) * (across(e, far) - across(e, i));
        if (area < bestArea) {
            bestArea = area;
            bestAngle = std::atan2(e[1], e[0]);
        }
    }
    return -bestAngle;
}

// The sides of the free squares a map keeps, level by level: 1 to 16, then
// four a doubling (20, 24, 28, 32, 40, ...) up to 65536; each at most twice
// the one below it.
constexpr uint32_t kSquareLevels = 64;
uint32_t squareSide(uint32_t level) {
    if (level < 16) return level + 1;
    const uint32_t octave = (level - 16) / 4, step = (level - 16) % 4;
    return (16u << octave) + (4u << octave) * (step + 1);
}

// Bit rows: bit x of a row is bit x % 64 of its word x / 64.
uint32_t wordsFor(uint32_t bits) { return (bits + 63) / 64; }

uint64_t bitRange(uint32_t first, uint32_t count) {
    return (count == 64 ? ~uint64_t(0) : ((uint64_t(1) << count) - 1)) << first;
}

void setBits(uint64_t* row, uint32_t from, uint32_t to) {  // [from, to)
    while (from < to) {
        const uint32_t first = from & 63, count = std::min(64 - first, to - from);
        row[from >> 6] |= bitRange(first, count);
        from += count;
    }
}

void clearBits(uint64_t* row, uint32_t from, uint32_t to) {  // [from, to)
    while (from < to) {
        const uint32_t first = from & 63, count = std::min(64 - first, to - from);
        row[from >> 6] &= ~bitRange(first, count);
        from += count;
    }
}

// The first bit in [from, end) equal to `value`, or `end`.
uint32_t findBit(const uint64_t* row, uint32_t from, uint32_t end, bool value) {
    while (from < end) {
        const uint32_t word = from >> 6;
        const uint64_t bits = (value ? row[word] : ~row[word]) & (~uint64_t(0) << (from & 63));
        if (bits != 0) return std::min(end, (word << 6) + uint32_t(__builtin_ctzll(bits)));
        from = (word + 1) << 6;
    }
    return end;
}

using Run = std::array<uint32_t, 2>;  // [from, to)

// One orientation of a chart at one density: its footprint with gutter, as runs per row.
struct Mask {
    uint32_t width = 0, height = 0;  // footprint's span + 2 · padding
    std::vector<uint32_t> rowStart;  // height + 1 offsets into runs
    std::vector<Run> runs;
    // Solid squares of side squareSide(level) in the mask (top-left texel at
    // row, column) that a position's free squares must hold before its runs
    // are tested: first the largest centred in it (else its first footprint
    // texel), then, for masks first fit places, the largest in each of its
    // outer thirds (top, bottom, left, right) where it is larger than 1.
    struct Square {
        uint32_t level = 0, row = 0, column = 0;
    };
    std::vector<Square> squares;
    uint64_t footprint = 0;  // texels in the footprint
    // Per column: the first row the mask covers and the one after its last
    // (top == height: an empty column), for the skyline.
    std::vector<uint32_t> top, bottom;
};

// The chart's UVs turned by its smallest rectangle and with v flipped: the
// texel-space shape, before the scale, the quarter turns and the translation.
struct ChartShape {
    std::vector<Point> base;
    double rotation = 0.0;
    double longestSide = 0.0;  // of the smallest rectangle, in surface units
};

// Texel positions of the shape at `density` after `quarterTurns` (each
// (x, y) -> (-y, x), clockwise in the image), placed in the footprint's span:
// the bounding box centred in floor(extent) + 1 texels on each axis.
std::vector<Point> spanPositions(const ChartShape& shape, double density, int quarterTurns,
                                 std::array<uint32_t, 2>& span) {
    std::vector<Point> p(shape.base.size());
    Point lo{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
    Point hi{{-lo[0], -lo[1]}};
    for (size_t v = 0; v < p.size(); ++v) {
        Point q{{shape.base[v][0] * density, shape.base[v][1] * density}};
        for (int k = 0; k < quarterTurns; ++k) q = {-q[1], q[0]};
        p[v] = q;
        for (size_t a = 0; a < 2; ++a) {
            lo[a] = std::min(lo[a], q[a]);
            hi[a] = std::max(hi[a], q[a]);
        }
    }
    Point shift{};
    for (size_t a = 0; a < 2; ++a) {
        const double extent = hi[a] - lo[a];
        span[a] = uint32_t(std::floor(extent + 4.0 * atlas::kTexelSlack)) + 1;
        shift[a] = 0.5 * (double(span[a]) - extent) - lo[a];
    }
    for (Point& q : p) q = {q[0] + shift[0], q[1] + shift[1]};
    return p;
}

// The level of the largest square side at most `side`.
uint32_t levelAtMost(uint32_t side) {
    uint32_t level = 0;
    while (level + 1 < kSquareLevels && squareSide(level + 1) <= side) ++level;
    return level;
}

// Adds to m.squares the largest solid square with its top-left texel in each
// outer third of the mask (`bits`: its texels, `words` a row), the first in
// scan order among equals, where larger than one texel and not one already
// there.
void addOuterSquares(const std::vector<uint64_t>& bits, uint32_t words, Mask& m) {
    const uint32_t w = m.width, h = m.height;
    // side[r][c]: the largest solid square with its top-left texel at (r, c).
    std::vector<uint32_t> side(size_t(w + 1) * (h + 1), 0);
    const auto at = [&](uint32_t r, uint32_t c) -> uint32_t& { return side[size_t(r) * (w + 1) + c]; };
    for (uint32_t r = h; r-- > 0;)
        for (uint32_t c = w; c-- > 0;)
            if ((bits[size_t(r) * words + c / 64] >> (c % 64)) & 1)
                at(r, c) = 1 + std::min({at(r + 1, c), at(r, c + 1), at(r + 1, c + 1)});
    const std::array<std::array<uint32_t, 4>, 4> thirds{{
        {{0, std::max(1u, h / 3), 0, w}},      // top: rows [0, h/3), all columns
        {{h - std::max(1u, h / 3), h, 0, w}},  // bottom
        {{0, h, 0, std::max(1u, w / 3)}},      // left
        {{0, h, w - std::max(1u, w / 3), w}},  // right
    }};
    for (const auto& third : thirds) {
        Mask::Square best;
        uint32_t bestSide = 0;
        for (uint32_t r = third[0]; r < third[1]; ++r)
            for (uint32_t c = third[2]; c < third[3]; ++c)
                if (at(r, c) > bestSide) {
                    bestSide = at(r, c);
                    best = {0, r, c};
                }
        if (bestSide < 2) continue;
        best.level = levelAtMost(bestSide);
        const bool known = std::any_of(m.squares.begin(), m.squares.end(), [&](const Mask::Square& q) {
            return q.level == best.level && q.row == best.row && q.column == best.column;
        });
        if (!known) m.squares.push_back(best);
    }
}

// The footprint of the chart's triangles over `span` (closed texel squares
// meeting a triangle, grown by atlas::kTexelSlack: texel_raster.h), dilated by
// `padding`.
Mask rasterize(const ChartUv& chart, const std::vector<Point>& p, const std::array<uint32_t, 2>& span,
               uint32_t padding) {
    const uint32_t width = span[0], height = span[1];
    const uint32_t words = wordsFor(width);
    std::vector<uint64_t> bits(size_t(words) * height, 0);
    for (const auto& c : chart.corners)
        atlas::forEachTexelRow({{p[c[0]], p[c[1]], p[c[2]]}}, [&](int64_t j, int64_t first, int64_t last) {
            if (j < 0 || j >= int64_t(height)) return;
            first = std::max<int64_t>(0, first);
            last = std::min<int64_t>(int64_t(width) - 1, last);
            if (first <= last) setBits(&bits[size_t(j) * words], uint32_t(first), uint32_t(last + 1));
        });

    Mask m;
    m.width = width + 2 * padding;
    m.height = height + 2 * padding;
    const uint32_t maskWords = wordsFor(m.width);
    std::vector<uint64_t> dilated(size_t(maskWords) * m.height, 0);
    Mask::Square first;
    for (uint32_t j = 0; j < height; ++j) {
        const uint64_t* row = &bits[size_t(j) * words];
        for (uint32_t from = findBit(row, 0, width, true); from < width;) {
            const uint32_t to = findBit(row, from, width, false);
            m.footprint += to - from;
            if (m.footprint == to - from) first = {0, j + padding, from + padding};  // the first run
            // Footprint column x is mask column x + padding; its gutter reaches padding either way.
            for (uint32_t r = j; r <= j + 2 * padding; ++r)
                setBits(&dilated[size_t(r) * maskWords], from, to + 2 * padding);
            from = findBit(row, to, width, true);
        }
    }
    m.rowStart.reserve(m.height + 1);
    for (uint32_t r = 0; r < m.height; ++r) {
        m.rowStart.push_back(uint32_t(m.runs.size()));
        const uint64_t* row = &dilated[size_t(r) * maskWords];
        for (uint32_t from = findBit(row, 0, m.width, true); from < m.width;) {
            const uint32_t to = findBit(row, from, m.width, false);
            m.runs.push_back({from, to});
            from = findBit(row, to, m.width, true);
        }
    }
    m.rowStart.push_back(uint32_t(m.runs.size()));
    m.top.assign(m.width, m.height);
    m.bottom.assign(m.width, 0);
    for (uint32_t r = 0; r < m.height; ++r)
        for (uint32_t k = m.rowStart[r]; k < m.rowStart[r + 1]; ++k)
            for (uint32_t x = m.runs[k][0]; x < m.runs[k][1]; ++x) {
                m.top[x] = std::min(m.top[x], r);
                m.bottom[x] = r + 1;
            }
    m.squares.push_back(first);
    for (uint32_t level = kSquareLevels; level-- > 0;) {
        const uint32_t side = squareSide(level);
        if (side > m.width || side > m.height) continue;
        const uint32_t row = (m.height - side) / 2, column = (m.width - side) / 2;
        bool solid = true;
        for (uint32_t r = row; r < row + side && solid; ++r) {
            bool covered = false;
            for (uint32_t k = m.rowStart[r]; k < m.rowStart[r + 1]; ++k)
                covered = covered || (m.runs[k][0] <= column && m.runs[k][1] >= column + side);
            solid = covered;
        }
        if (solid) {
            m.squares[0] = {level, row, column};
            break;
        }
    }
    if (uint64_t(m.width) * m.height <= kOuterSquaresTexels) addOuterSquares(dilated, maskWords, m);
    return m;
}

struct Position {
    uint32_t y = 0, x = 0;  // the mask's top-left texel; scan order is (y, x)
    bool operator<(const Position& o) const { return y != o.y ? y < o.y : x < o.x; }
};

// One map's occupancy as free bits (set: free; the bits past the edge are
// clear), and per level j of a pyramid the free squares of side s =
// squareSide(j): bit (x, y) set when every texel of [x, x + s) × [y, y + s)
// is free. A
// square level is built from the one below it the first time a mask asks for
// it, then kept exact as charts are placed, over the placed box only.
class Map {
public:
    explicit Map(uint32_t size) : m_size(size), m_words(wordsFor(size)) {
        Level free;
        free.rows.assign(size_t(m_words) * size, 0);
        for (uint32_t y = 0; y < size; ++y) setBits(&free.rows[size_t(y) * m_words], 0, size);
        free.squares = free.rows;
        free.rowCount.assign(size, size);
        m_levels.push_back(std::move(free));
        m_sky.assign(size, 0);
    }

    // The skyline position of `mask`: the lowest place (by its bottom row,
    // then the leftmost) where it rests on what is placed, every column at
    // or below the skyline (each column of the map free from its skyline
    // down). Columns are tried every max(1, width / 8) texels, then one by
    // one around the best of those.
    std::optional<Position> drop(const Mask& mask) const {
        if (mask.width > m_size || mask.height > m_size) return std::nullopt;
        const uint32_t last = m_size - mask.width, step = std::max<uint32_t>(1, mask.width / kSkylineSteps);
        auto restsAt = [&](uint32_t x) {
            uint32_t y = 0;
            for (uint32_t c = 0; c < mask.width; ++c)
                if (mask.top[c] < mask.height && m_sky[x + c] > mask.top[c])
                    y = std::max(y, m_sky[x + c] - mask.top[c]);
            return y;
        };
        std::optional<Position> best;
        auto consider = [&](uint32_t x) {
            const uint32_t y = restsAt(x);
            if (y + mask.height > m_size) return;
            if (!best || y < best->y || (y == best->y && x < best->x)) best = Position{y, x};
        };
        for (uint32_t x = 0; x <= last; x += step) consider(x);
        if (best && step > 1) {
            const uint32_t around = best->x, first = around >= step ? around - step + 1 : 0;
            for (uint32_t x = first; x <= std::min(last, around + step - 1); ++x) consider(x);
        }
        return best;
    }

    // The first position in scan order before `limit` where `mask` overlaps
    // nothing: the positions where every square of the mask is free, in scan
    // order, each tested run by run. After prepare(mask); concurrent calls
    // are safe.
    // The square levels firstFit(mask, ...) reads, built.
    void prepare(const Mask& mask) {
        for (const Mask::Square& q : mask.squares) squareLevel(q.level);
    }

    std::optional<Position> firstFit(const Mask& mask, const Position& limit) const {
        if (mask.width > m_size || mask.height > m_size) return std::nullopt;
        const uint32_t yLast = std::min(m_size - mask.height, limit.y), xLast = m_size - mask.width;
        for (uint32_t y = 0; y <= yLast; ++y) {
            // The candidates are found along the square with the fewest free in its row.
            const Mask::Square* scarcest = &mask.squares[0];
            for (const Mask::Square& q : mask.squares)
                if (m_levels[q.level].rowCount[y + q.row] < m_levels[scarcest->level].rowCount[y + scarcest->row])
                    scarcest = &q;
            if (m_levels[scarcest->level].rowCount[y + scarcest->row] == 0) continue;
            const uint32_t end = y == limit.y ? std::min(limit.x, xLast + 1) : xLast + 1;  // x < end
            const uint64_t* along = &m_levels[scarcest->level].squares[size_t(y + scarcest->row) * m_words];
            for (uint32_t x = 0; x < end;) {
                x = findBit(along, x + scarcest->column, end + scarcest->column, true) - scarcest->column;
                if (x == end) break;
                // Bit i: every square free with the mask at x + i.
                uint64_t free = end - x >= 64 ? ~uint64_t(0) : (uint64_t(1) << (end - x)) - 1;
                for (const Mask::Square& q : mask.squares)
                    free &= bitsFrom(&m_levels[q.level].squares[size_t(y + q.row) * m_words], x + q.column);
                if (free == 0) {
                    x += 64;
                    continue;
                }
                x += uint32_t(__builtin_ctzll(free));
                const uint32_t next = collision(mask, x, y, end);
                if (next == x) return Position{y, x};
                x = next;
            }
        }
        return std::nullopt;
    }

    void place(const Mask& mask, const Position& at) {
        for (uint32_t c = 0; c < mask.width; ++c)
            if (mask.top[c] < mask.height) m_sky[at.x + c] = std::max(m_sky[at.x + c], at.y + mask.bottom[c]);
        Level& free = m_levels[0];
        for (uint32_t r = 0; r < mask.height; ++r) {
            uint64_t* bits = &free.rows[size_t(at.y + r) * m_words];
            for (uint32_t k = mask.rowStart[r]; k < mask.rowStart[r + 1]; ++k)
                clearBits(bits, at.x + mask.runs[k][0], at.x + mask.runs[k][1]);
        }
        const uint32_t wordFirst = at.x / 64, wordLast = (at.x + mask.width - 1) / 64;
        for (uint32_t y = at.y; y < at.y + mask.height; ++y) refreshSquares(0, y, wordFirst, wordLast);
        for (size_t j = 1; j < m_levels.size(); ++j) {
            const uint32_t side = squareSide(uint32_t(j)), lower = side - squareSide(uint32_t(j - 1));
            const uint32_t yFirst = at.y >= side - 1 ? at.y - (side - 1) : 0;
            for (uint32_t y = yFirst; y < at.y + mask.height; ++y) {
                uint64_t* out = &m_levels[j].rows[size_t(y) * m_words];
                const uint64_t* a = &m_levels[j - 1].rows[size_t(y) * m_words];
                for (uint32_t w = wordFirst; w <= wordLast; ++w)
                    out[w] = y + side <= m_size ? a[w] & a[size_t(lower) * m_words + w] : 0;
            }
            const uint32_t squareFirst = (at.x >= side - 1 ? at.x - (side - 1) : 0) / 64;
            for (uint32_t y = yFirst; y < at.y + mask.height; ++y) refreshSquares(j, y, squareFirst, wordLast);
        }
    }

private:
    struct Level {
        std::vector<uint64_t> rows;      // bit (x, y): [x] × [y, y + s) free
        std::vector<uint64_t> squares;   // bit (x, y): [x, x + s) × [y, y + s) free
        std::vector<uint32_t> rowCount;  // squares per row
    };

    const Level& squareLevel(uint32_t j) {
        while (m_levels.size() <= j) {
            // Rows [y, y + s) free: those of the level below at y and at y + s - its side.
            const size_t below = m_levels.size() - 1;
            const uint32_t side = squareSide(uint32_t(below + 1)), lower = side - squareSide(uint32_t(below));
            Level level;
            level.rows.assign(size_t(m_words) * m_size, 0);
            level.squares.assign(size_t(m_words) * m_size, 0);
            level.rowCount.assign(m_size, 0);
            for (uint32_t y = 0; y + side <= m_size; ++y)
                for (uint32_t w = 0; w < m_words; ++w)
                    level.rows[size_t(y) * m_words + w] = m_levels[below].rows[size_t(y) * m_words + w] &
                                                          m_levels[below].rows[size_t(y + lower) * m_words + w];
            m_levels.push_back(std::move(level));
            for (uint32_t y = 0; y < m_size; ++y) refreshSquares(m_levels.size() - 1, y, 0, m_words - 1);
        }
        return m_levels[j];
    }

    // Level j's squares of row y over words [first, last], from its rows: bit x
    // set when bits x .. x + s - 1 are (runs doubled, then one overlapping step).
    void refreshSquares(size_t j, uint32_t y, uint32_t first, uint32_t last) {
        Level& level = m_levels[j];
        const uint64_t* in = &level.rows[size_t(y) * m_words];
        uint64_t* out = &level.squares[size_t(y) * m_words];
        const uint32_t side = squareSide(uint32_t(j));
        const uint32_t reach = std::min(m_words - 1, last + (side + 63) / 64);
        m_scratch.assign(in + first, in + reach + 1);
        for (uint32_t length = 1; length < side;) {
            const uint32_t step = std::min(length, side - length), skip = step >> 6, shift = step & 63;
            length += step;
            for (size_t w = 0; w < m_scratch.size(); ++w) {
                const uint64_t at = w + skip < m_scratch.size() ? m_scratch[w + skip] : 0;
                const uint64_t ahead = w + skip + 1 < m_scratch.size() ? m_scratch[w + skip + 1] : 0;
                m_scratch[w] &= shift == 0 ? at : (at >> shift) | (ahead << (64 - shift));
            }
        }
        for (uint32_t w = first; w <= last; ++w) {
            level.rowCount[y] += uint32_t(__builtin_popcountll(m_scratch[w - first]));
            level.rowCount[y] -= uint32_t(__builtin_popcountll(out[w]));
            out[w] = m_scratch[w - first];
        }
    }

    // x when the mask at (x, y) overlaps nothing, else the first x' > x where
    // the run found taken is free (xEnd when there is none before it). Rows
    // from the outside in: the centre's square is free already.
    uint32_t collision(const Mask& mask, uint32_t x, uint32_t y, uint32_t xEnd) const {
        const std::vector<uint64_t>& free = m_levels[0].rows;
        for (uint32_t i = 0; i < mask.height; ++i) {
            const uint32_t r = i % 2 == 0 ? i / 2 : mask.height - 1 - i / 2;
            const uint64_t* bits = &free[size_t(y + r) * m_words];
            for (uint32_t k = mask.rowStart[r]; k < mask.rowStart[r + 1]; ++k) {
                const uint32_t from = x + mask.runs[k][0], to = x + mask.runs[k][1];
                const uint32_t taken = findBit(bits, from, to, false);
                if (taken == to) continue;
                const uint32_t length = mask.runs[k][1] - mask.runs[k][0], last = xEnd + mask.runs[k][0];
                for (uint32_t at = taken;;) {
                    const uint32_t start = findBit(bits, at, last, true);
                    if (start == last) return xEnd;
                    at = findBit(bits, start, m_size, false);
                    if (at - start >= length) return start - mask.runs[k][0];
                }
            }
        }
        return x;
    }

    // The 64 bits of a row of the map from bit `from` (bits past the row clear).
    uint64_t bitsFrom(const uint64_t* row, uint32_t from) const {
        const uint32_t word = from >> 6, shift = from & 63;
        if (word >= m_words) return 0;
        const uint64_t low = row[word] >> shift;
        return shift == 0 || word + 1 >= m_words ? low : low | (row[word + 1] << (64 - shift));
    }

    uint32_t m_size, m_words;
    std::vector<Level> m_levels;  // m_levels[0].rows: the free texels
    std::vector<uint32_t> m_sky;  // per column: every row from it down is free
    std::vector<uint64_t> m_scratch;
};

// Every chart's four orientations at one density.
using Masks = std::vector<std::array<Mask, 4>>;

Masks rasterizeAll(const Parameterization& param, const std::vector<ChartShape>& shapes, double density,
                   uint32_t padding) {
    Masks masks(shapes.size());
    tbb::parallel_for(size_t(0), shapes.size(), [&](size_t c) {
        for (int k = 0; k < 4; ++k) {
            std::array<uint32_t, 2> span{};
            const std::vector<Point> p = spanPositions(shapes[c], density, k, span);
            masks[c][size_t(k)] = rasterize(param.charts[c], p, span, padding);
        }
    });
    return masks;
}

struct Placement {
    uint32_t map = 0;
    Position at;
    int quarterTurns = 0;
};

// The charts (only the large ones with `largeOnly`) placed by the rule of
// atlas_pack.h into maps of `size`, at most `maxMaps` of them; nothing when a
// chart fits none.
std::optional<std::vector<Placement>> place(const Masks& masks, uint32_t size, size_t maxMaps, bool largeOnly = false) {
    std::vector<uint32_t> order(masks.size());
    for (uint32_t c = 0; c < order.size(); ++c) order[c] = c;
    auto large = [&](uint32_t c) { return masks[c][0].width * uint64_t(masks[c][0].height) > kLargeMaskTexels; };
    auto shortSide = [&](uint32_t c) { return std::min(masks[c][0].width, masks[c][0].height); };
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        if (large(a) != large(b)) return large(a);
        if (large(a) && shortSide(a) != shortSide(b)) return shortSide(a) > shortSide(b);
        return masks[a][0].footprint > masks[b][0].footprint;
    });
    std::vector<Map> maps;
    std::vector<Placement> placements(masks.size());
    for (const uint32_t c : order) {
        if (largeOnly && !large(c)) break;  // the large come first
        for (uint32_t m = 0;; ++m) {
            const bool opened = m == maps.size();
            if (opened) {
                if (maps.size() == maxMaps) return std::nullopt;
                maps.emplace_back(size);
            }
            std::optional<Position> best;
            int bestTurns = 0;
            if (large(c)) {
                for (int k = 0; k < 4; ++k) {
                    const Mask& mask = masks[c][size_t(k)];
                    const std::optional<Position> at = maps[m].drop(mask);
                    if (at && (!best || at->y + mask.height < best->y + masks[c][size_t(bestTurns)].height)) {
                        best = at;
                        bestTurns = k;
                    }
                }
            } else {
                // The four turns searched at once; the first position wins, then the smaller turn.
                std::array<std::optional<Position>, 4> at;
                for (const Mask& mask : masks[c]) maps[m].prepare(mask);
                tbb::parallel_for(0, 4, [&](int k) {
                    at[size_t(k)] = maps[m].firstFit(masks[c][size_t(k)], {size, 0});
                });
                for (int k = 0; k < 4; ++k)
                    if (at[size_t(k)] && (!best || *at[size_t(k)] < *best)) {
                        best = at[size_t(k)];
                        bestTurns = k;
                    }
            }
            if (best) {
                maps[m].place(masks[c][size_t(bestTurns)], *best);
                placements[c] = {m, *best, bestTurns};
                break;
            }
            if (opened) return std::nullopt;  // larger than a map (packCharts checks it first)
        }
    }
    return placements;
}

struct SizeSearch {
    uint32_t fails = 0, fits = 0;                      // fits 0: even the largest size fails
    std::optional<std::vector<Placement>> placements;  // at `fits`
};

// The smallest multiple of 4 above `fails` and at most `largest` at which
// the charts (the large ones with `largeOnly`) fit one map: up from `from` by
// the factor `step` (at least 4 texels) until one does, then two sizes a
// third and two thirds of the way in packed at once (the same result on any
// number of threads: both are always tried) until the sizes that fit and
// fail are within 4 texels or 1 / kSizeTolerance of the size.
SizeSearch smallestSize(const Masks& masks, bool largeOnly, uint32_t fails, uint32_t from, uint32_t largest,
                        double step) {
    SizeSearch out;
    out.fails = fails;
    for (uint32_t size = from; size <= largest;) {
        out.placements = place(masks, size, 1, largeOnly);
        if (out.placements) {
            out.fits = size;
            break;
        }
        out.fails = size;
        if (size == largest) break;
        size = std::min(largest, std::max(size + 4, (uint32_t(size * step) + 3) / 4 * 4));
    }
    while (out.fits != 0 && out.fits - out.fails > std::max<uint32_t>(4, out.fits / kSizeTolerance)) {
        const uint32_t third = std::max<uint32_t>(1, (out.fits - out.fails) / 12);
        const uint32_t sizes[2] = {std::min(out.fits - 4, out.fails + 4 * third),
                                   std::min(out.fits - 4, std::max(out.fails + 4, out.fits - 4 * third))};
        std::optional<std::vector<Placement>> trials[2];
        tbb::parallel_for(0, 2, [&](int i) { trials[i] = place(masks, sizes[i], 1, largeOnly); });
        if (trials[0]) {
            out.fits = sizes[0];
            out.placements = std::move(trials[0]);
        } else if (trials[1]) {
            out.fails = sizes[0];
            out.fits = sizes[1];
            out.placements = std::move(trials[1]);
        } else {
            out.fails = std::max(sizes[0], sizes[1]);
        }
    }
    return out;
}

}  // namespace

Result<Packing> packCharts(const Parameterization& param, const PackOptions& options) {
    const uint32_t padding = options.padding;
    if (param.charts.empty()) return invalidArgument("pack: no chart");
    if (!std::isfinite(options.texelsPerUnit) || options.texelsPerUnit < 0.0)
        return invalidArgument("pack: texelsPerUnit must be finite and not negative");
    if (options.texelsPerUnit == 0.0 && options.size == 0)
        return invalidArgument("pack: texelsPerUnit and size cannot both be 0");
    if (options.size != 0 && options.size <= 2 * uint64_t(padding))
        return invalidArgument("pack: size " + std::to_string(options.size) + " must be above twice the padding (" +
                               std::to_string(padding) + ")");
    if (options.maxSize < 4) return invalidArgument("pack: maxSize must be at least 4");
    if (options.size > kLargestEdge || options.maxSize > kLargestEdge)
        return invalidArgument("pack: size and maxSize must be at most " + std::to_string(kLargestEdge));
    for (size_t c = 0; c < param.charts.size(); ++c) {
        const ChartUv& chart = param.charts[c];
        bool valid = !chart.corners.empty();
        for (const auto& corner : chart.corners)
            for (uint32_t v : corner) valid = valid && v < chart.uvs.size();
        for (const Point& uv : chart.uvs) valid = valid && std::isfinite(uv[0]) && std::isfinite(uv[1]);
        if (!valid)
            return invalidArgument("pack: chart " + std::to_string(c) +
                                   " has no triangle, a corner out of range or a UV not finite");
    }

    // Each chart turned to its smallest rectangle, v flipped.
    std::vector<ChartShape> shapes(param.charts.size());
    double totalArea = 0.0, longestSide = 0.0;
    tbb::parallel_for(size_t(0), shapes.size(), [&](size_t c) {
        const ChartUv& chart = param.charts[c];
        ChartShape& shape = shapes[c];
        shape.rotation = smallestRectangleRotation(convexHull(chart.uvs));
        const double cs = std::cos(shape.rotation), sn = std::sin(shape.rotation);
        Point lo{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
        Point hi{{-lo[0], -lo[1]}};
        shape.base.resize(chart.uvs.size());
        for (size_t v = 0; v < chart.uvs.size(); ++v) {
            const Point& q = chart.uvs[v];
            shape.base[v] = {cs * q[0] - sn * q[1], -(sn * q[0] + cs * q[1])};
            for (size_t a = 0; a < 2; ++a) {
                lo[a] = std::min(lo[a], shape.base[v][a]);
                hi[a] = std::max(hi[a], shape.base[v][a]);
            }
        }
        shape.longestSide = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    });
    for (size_t c = 0; c < shapes.size(); ++c) {
        longestSide = std::max(longestSide, shapes[c].longestSide);
        for (const auto& corner : param.charts[c].corners)
            totalArea += 0.5 * std::abs(signedUvArea(param.charts[c].uvs[corner[0]], param.charts[c].uvs[corner[1]],
                                                     param.charts[c].uvs[corner[2]]));
    }

    Packing out;
    out.padding = padding;
    Masks masks;
    std::optional<std::vector<Placement>> placements;
    if (options.texelsPerUnit > 0.0) {
        out.texelsPerUnit = options.texelsPerUnit;
        const uint32_t edge = options.size != 0 ? options.size : options.maxSize;
        // Before rasterizing: a chart far over the edge is refused by its rectangle alone.
        if (longestSide * out.texelsPerUnit + 2.0 * padding > 2.0 * edge + 2.0)
            for (size_t c = 0; c < shapes.size(); ++c)
                if (shapes[c].longestSide * out.texelsPerUnit + 2.0 * padding > 2.0 * edge + 2.0)
                    return invalidArgument("pack: chart " + std::to_string(c) + " needs a map of about " +
                                           std::to_string(uint64_t(shapes[c].longestSide * out.texelsPerUnit)) +
                                           " texels, over the maps' " + std::to_string(edge));
        masks = rasterizeAll(param, shapes, out.texelsPerUnit, padding);
        uint64_t maskTexels = 0;
        uint32_t widest = 0;
        for (size_t c = 0; c < masks.size(); ++c) {
            const uint32_t needs = std::max(masks[c][0].width, masks[c][0].height);
            widest = std::max(widest, needs);
            if (needs > edge)
                return invalidArgument("pack: chart " + std::to_string(c) + " needs a map of " +
                                       std::to_string(options.size != 0 ? needs : (needs + 3) / 4 * 4) +
                                       " texels, over the maps' " + std::to_string(edge));
            for (const Run& run : masks[c][0].runs) maskTexels += run[1] - run[0];
        }
        if (options.size != 0) {
            out.size = options.size;
            placements = place(masks, out.size, masks.size());
        } else {
            // The smallest multiple of 4 at which the large charts alone fit one map (cheap: they
            // are few), from a size no smaller one can (the widest mask, the masks' area); then the
            // smallest at which everything does, from there.
            const uint32_t largest = options.maxSize / 4 * 4;
            const uint32_t lower =
                (std::max<uint32_t>(widest, uint32_t(std::ceil(std::sqrt(double(maskTexels))))) + 3) / 4 * 4;
            const SizeSearch large = smallestSize(masks, true, lower - 4, lower, largest, 1.06);
            SizeSearch all;
            if (large.fits != 0) all = smallestSize(masks, false, large.fails, large.fits, largest, 1.015);
            const uint32_t fits = all.fits;
            placements = std::move(all.placements);
            out.size = fits != 0 ? fits : options.maxSize;
            if (fits == 0) placements = place(masks, out.size, masks.size());
        }
    } else {
        // The largest density that fits one map: down from an upper bound until one fits, then bisection.
        out.size = options.size;
        const double byArea = double(out.size) / std::sqrt(totalArea);
        const double bySide = double(out.size - 2 * padding) / longestSide * (1.0 - 1e-9);
        double density = std::min(byArea, bySide), fails = 0.0, fits = 0.0;
        // Packs at `density`; keeps the packing and records the density as fitting when it fits.
        auto tryDensity = [&](double d) {
            Masks trialMasks = rasterizeAll(param, shapes, d, padding);
            std::optional<std::vector<Placement>> trial = place(trialMasks, out.size, 1);
            if (!trial) return false;
            fits = d;
            masks = std::move(trialMasks);
            placements = std::move(trial);
            return true;
        };
        while (!tryDensity(density)) {
            if (longestSide * density < 1.0)
                return invalidArgument("pack: the " + std::to_string(shapes.size()) + " charts fit one map of " +
                                       std::to_string(out.size) + " texels with a padding of " +
                                       std::to_string(padding) + " at no density");
            fails = density;
            density *= 0.85;
        }
        while (fails != 0.0 && fails > fits * (1.0 + kDensityTolerance)) {
            density = std::sqrt(fits * fails);
            if (!tryDensity(density)) fails = density;
        }
        out.texelsPerUnit = fits;
    }
    if (!placements) return internalError("pack: a chart fits no map");

    out.charts.resize(param.charts.size());
    for (size_t c = 0; c < param.charts.size(); ++c) {
        const Placement& at = (*placements)[c];
        const Mask& mask = masks[c][size_t(at.quarterTurns)];
        PackedChart& packed = out.charts[c];
        packed.map = at.map;
        out.mapCount = std::max(out.mapCount, at.map + 1);
        std::array<uint32_t, 2> span{};
        packed.texels = spanPositions(shapes[c], out.texelsPerUnit, at.quarterTurns, span);
        for (Point& q : packed.texels) q = {q[0] + double(at.at.x + padding), q[1] + double(at.at.y + padding)};
        packed.rotationRadians = std::remainder(shapes[c].rotation - at.quarterTurns * 0.5 * kPi, 2.0 * kPi);
        packed.box = {at.at.x, at.at.y, at.at.x + mask.width, at.at.y + mask.height};
        packed.footprintTexels = mask.footprint;
        out.footprintTexels += mask.footprint;
    }
    out.utilization = double(out.footprintTexels) / (double(out.mapCount) * double(out.size) * double(out.size));
    return out;
}

}  // namespace octex
