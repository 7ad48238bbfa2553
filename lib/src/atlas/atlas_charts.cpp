// Atlas charts: welding, edge adjacency and region growing (atlas_charts.h).
#include "octex/atlas_charts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

namespace octex {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double degreesOfCosine(double c) { return std::acos(std::clamp(c, -1.0, 1.0)) * (180.0 / kPi); }
Vec3d added(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

// The grid cell of a point for welding: (p - origin) / cell, floored.
struct CellKey {
    int64_t x, y, z;
    bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellKeyHash {
    size_t operator()(const CellKey& k) const {
        uint64_t h = uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= uint64_t(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return size_t(h);
    }
};

// Welds positions closer than `tolerance`: each vertex, in index order, joins
// the lowest-index representative within the tolerance in the 27 grid cells
// around it, or becomes a representative. Non-finite positions stay alone.
void weld(const std::vector<std::array<float, 3>>& positions, const Vec3d& origin, double tolerance,
          ChartSegmentation& out) {
    out.weldedVertexOf.assign(positions.size(), 0);
    const double cell = tolerance > 0.0 ? tolerance : 1.0;
    std::unordered_map<CellKey, std::vector<uint32_t>, CellKeyHash> grid;
    grid.reserve(positions.size());
    for (size_t v = 0; v < positions.size(); ++v) {
        const Vec3d p = toDouble(positions[v]);
        if (!isFinite(p)) {
            out.weldedVertexOf[v] = uint32_t(out.weldedPositions.size());
            out.weldedPositions.push_back(p);
            continue;
        }
        const CellKey key{int64_t(std::floor((p[0] - origin[0]) / cell)),
                          int64_t(std::floor((p[1] - origin[1]) / cell)),
                          int64_t(std::floor((p[2] - origin[2]) / cell))};
        uint32_t best = std::numeric_limits<uint32_t>::max();
        const int reach = tolerance > 0.0 ? 1 : 0;
        for (int dx = -reach; dx <= reach; ++dx)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dz = -reach; dz <= reach; ++dz) {
                    const auto it = grid.find({key.x + dx, key.y + dy, key.z + dz});
                    if (it == grid.end()) continue;
                    for (uint32_t w : it->second) {
                        const Vec3d d = sub(out.weldedPositions[w], p);
                        const bool close = tolerance > 0.0 ? dot(d, d) <= tolerance * tolerance : dot(d, d) == 0.0;
                        if (close && w < best) best = w;
                    }
                }
        if (best == std::numeric_limits<uint32_t>::max()) {
            best = uint32_t(out.weldedPositions.size());
            out.weldedPositions.push_back(p);
            grid[key].push_back(best);
        }
        out.weldedVertexOf[v] = best;
    }
}

// Edges of welded vertices: each non-degenerate triangle's three, grouped.
struct EdgeTable {
    std::vector<std::array<uint32_t, 3>> edgeOf;  // triangle -> its edges (corner k to k + 1)
    std::vector<uint32_t> first;                  // edge -> its first entry in `triangles`
    std::vector<uint32_t> triangles;              // the triangles of each edge, in index order
    std::vector<double> length;                   // edge -> length
};

EdgeTable buildEdges(const ChartSegmentation& seg, const std::vector<char>& degenerate) {
    struct Entry {
        uint64_t key;
        uint32_t triangle, corner;
    };
    std::vector<Entry> entries;
    entries.reserve(seg.weldedTriangles.size() * 3);
    for (size_t t = 0; t < seg.weldedTriangles.size(); ++t) {
        if (degenerate[t]) continue;
        const auto& tri = seg.weldedTriangles[t];
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t a = tri[k], b = tri[(k + 1) % 3];
            entries.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(t), k});
        }
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return a.key != b.key             ? a.key < b.key
               : a.triangle != b.triangle ? a.triangle < b.triangle
                                          : a.corner < b.corner;
    });
    EdgeTable table;
    table.edgeOf.assign(seg.weldedTriangles.size(), {0, 0, 0});
    table.triangles.reserve(entries.size());
    for (size_t i = 0; i < entries.size(); ++i) {
        if (i == 0 || entries[i].key != entries[i - 1].key) {
            table.first.push_back(uint32_t(i));
            const uint32_t a = uint32_t(entries[i].key >> 32), b = uint32_t(entries[i].key);
            table.length.push_back(length(sub(seg.weldedPositions[a], seg.weldedPositions[b])));
        }
        table.edgeOf[entries[i].triangle][entries[i].corner] = uint32_t(table.first.size() - 1);
        table.triangles.push_back(entries[i].triangle);
    }
    table.first.push_back(uint32_t(entries.size()));
    return table;
}

}  // namespace

Vec3d triangleNormal(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d n = cross(sub(b, a), sub(c, a));
    const double len = length(n);
    if (!(len > 0.0) || !std::isfinite(len)) return {0.0, 0.0, 0.0};
    return scaled(n, 1.0 / len);
}

double angleDegrees(const Vec3d& a, const Vec3d& b) { return degreesOfCosine(dot(a, b)); }

Result<ChartSegmentation> segmentCharts(const std::vector<std::array<float, 3>>& positions,
                                        const std::vector<std::array<uint32_t, 3>>& triangles,
                                        const ChartOptions& options) {
    if (!(options.maxNormalAngleDegrees > 0.0 && options.maxNormalAngleDegrees < 180.0))
        return invalidArgument("charts: maxNormalAngleDegrees must be in (0, 180)");
    if (!(options.maxCompactness >= 1.0)) return invalidArgument("charts: maxCompactness must be at least 1");
    if (!(options.weldRelativeTolerance >= 0.0) || !std::isfinite(options.weldRelativeTolerance))
        return invalidArgument("charts: weldRelativeTolerance must be finite and at least 0");
    if (!(options.minRelativeArea >= 0.0) || !std::isfinite(options.minRelativeArea))
        return invalidArgument("charts: minRelativeArea must be finite and at least 0");
    if (triangles.size() > size_t(std::numeric_limits<int32_t>::max()))
        return invalidArgument("charts: more than 2^31 - 1 triangles");
    if (positions.size() >= size_t(std::numeric_limits<uint32_t>::max()))
        return invalidArgument("charts: more than 2^32 - 2 vertices");
    for (size_t t = 0; t < triangles.size(); ++t)
        for (uint32_t v : triangles[t])
            if (v >= positions.size())
                return invalidArgument("charts: triangle " + std::to_string(t) + " has vertex index " +
                                       std::to_string(v) + " of " + std::to_string(positions.size()));

    // The bounding box of the finite positions sets the tolerances.
    Vec3d lo{{0.0, 0.0, 0.0}}, hi{{0.0, 0.0, 0.0}};
    bool any = false;
    for (const auto& q : positions) {
        const Vec3d p = toDouble(q);
        if (!isFinite(p)) continue;
        for (size_t a = 0; a < 3; ++a) {
            lo[a] = any ? std::min(lo[a], p[a]) : p[a];
            hi[a] = any ? std::max(hi[a], p[a]) : p[a];
        }
        any = true;
    }
    const double diagonal = length(sub(hi, lo));

    ChartSegmentation seg;
    weld(positions, lo, options.weldRelativeTolerance * diagonal, seg);

    // Welded triangles, their normals and areas, the degenerate ones.
    const size_t n = triangles.size();
    seg.weldedTriangles.resize(n);
    seg.triangleNormals.assign(n, {0.0, 0.0, 0.0});
    seg.chartOf.assign(n, -1);
    std::vector<double> area(n, 0.0);
    std::vector<Vec3d> centroid(n, {0.0, 0.0, 0.0});
    std::vector<char> degenerate(n, 0);
    const double minArea = options.minRelativeArea * diagonal * diagonal;
    for (size_t t = 0; t < n; ++t) {
        auto& w = seg.weldedTriangles[t];
        for (size_t k = 0; k < 3; ++k) w[k] = seg.weldedVertexOf[triangles[t][k]];
        const Vec3d& a = seg.weldedPositions[w[0]];
        const Vec3d& b = seg.weldedPositions[w[1]];
        const Vec3d& c = seg.weldedPositions[w[2]];
        const double ar = triangleArea(a, b, c);
        if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] || !isFinite(a) || !isFinite(b) || !isFinite(c) ||
            !(ar > minArea) || !std::isfinite(ar)) {
            degenerate[t] = 1;
            ++seg.degenerateTriangles;
            continue;
        }
        area[t] = ar;
        seg.triangleNormals[t] = triangleNormal(a, b, c);
        if (seg.triangleNormals[t] == Vec3d{0.0, 0.0, 0.0}) {  // the area passed, the normal underflowed
            degenerate[t] = 1;
            ++seg.degenerateTriangles;
            continue;
        }
        centroid[t] = scaled(added(added(a, b), c), 1.0 / 3.0);
    }
    const EdgeTable edges = buildEdges(seg, degenerate);
    const size_t edgeCount = edges.length.size();
    for (size_t e = 0; e < edgeCount; ++e)
        if (edges.first[e + 1] - edges.first[e] >= 3) ++seg.nonManifoldEdges;

    // Seeds: by decreasing area, ties by index.
    std::vector<uint32_t> seeds;
    for (size_t t = 0; t < n; ++t)
        if (!degenerate[t]) seeds.push_back(uint32_t(t));
    std::stable_sort(seeds.begin(), seeds.end(), [&](uint32_t a, uint32_t b) { return area[a] > area[b]; });

    // Per-chart state of edges and triangles, stamped with the chart's number
    // so nothing is cleared between charts.
    std::vector<int32_t> edgeStamp(edgeCount, -1), triedStamp(n, -1);
    std::vector<uint8_t> edgeUses(edgeCount, 0);
    std::vector<uint32_t> edgeFrom(edgeCount, 0);  // the start vertex of the edge in the chart's first triangle on it
    std::vector<uint32_t> edgeTriangle(edgeCount, 0);  // that triangle
    const double cosMax = std::cos(options.maxNormalAngleDegrees * kPi / 180.0);
    const double maxAngle = options.maxNormalAngleDegrees;

    std::vector<Vec3d> sums;                        // per chart: the area-weighted sum of its unit normals
    std::vector<double> bounds;                     // per chart: at least its largest angle to its mean normal
    using Candidate = std::pair<double, uint32_t>;  // (squared distance from the seed's centroid, triangle)
    for (uint32_t seed : seeds) {
        if (seg.chartOf[seed] >= 0) continue;
        const int32_t id = int32_t(seg.charts.size());
        Chart chart;
        Vec3d sum{{0.0, 0.0, 0.0}}, mean{{0.0, 0.0, 0.0}};
        double bound = 0.0;  // at least the largest angle of a member to `mean`
        std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> queue;
        queue.push({0.0, seed});
        triedStamp[seed] = id;
        while (!queue.empty()) {
            const uint32_t t = queue.top().second;
            queue.pop();
            const auto& tri = seg.weldedTriangles[t];
            const Vec3d& nt = seg.triangleNormals[t];

            // Edge-manifold and oriented; the perimeter after the join.
            bool refused = false;
            double perimeter = chart.perimeter;
            for (size_t k = 0; k < 3 && !refused; ++k) {
                const uint32_t e = edges.edgeOf[t][k];
                const uint8_t uses = edgeStamp[e] == id ? edgeUses[e] : 0;
                if (uses >= 2 || (uses == 1 && edgeFrom[e] == tri[k])) refused = true;
                if (uses == 1 && dot(seg.triangleNormals[edgeTriangle[e]], nt) < cosMax) refused = true;  // a crease
                perimeter += uses == 0 ? edges.length[e] : -edges.length[e];
            }
            if (refused) continue;

            // Normal deviation: the bound first, the exact count when it refuses.
            const Vec3d nextSum = added(sum, scaled(nt, area[t]));
            const double sumLength = length(nextSum);
            if (!(sumLength > 0.0)) continue;
            const Vec3d next = scaled(nextSum, 1.0 / sumLength);
            double nextBound =
                chart.triangles.empty() ? 0.0 : std::max(bound + angleDegrees(mean, next), angleDegrees(nt, next));
            if (nextBound > maxAngle) {
                double worst = dot(nt, next);
                for (uint32_t m : chart.triangles) worst = std::min(worst, dot(seg.triangleNormals[m], next));
                if (worst < cosMax) continue;
                nextBound = std::min(degreesOfCosine(worst), maxAngle);  // min: acos rounding at the limit
            }

            // Compactness: perimeter² / (4π area), or not growing.
            const double nextArea = chart.area + area[t];
            if (!chart.triangles.empty()) {
                const double before = chart.perimeter * chart.perimeter / (4.0 * kPi * chart.area);
                const double after = perimeter * perimeter / (4.0 * kPi * nextArea);
                if (after > options.maxCompactness && after > before) continue;
            }

            // Join.
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t e = edges.edgeOf[t][k];
                if (edgeStamp[e] != id) {
                    edgeStamp[e] = id;
                    edgeUses[e] = 1;
                    edgeFrom[e] = tri[k];
                    edgeTriangle[e] = t;
                } else {
                    edgeUses[e] = 2;
                }
            }
            sum = nextSum;
            mean = next;
            bound = nextBound;
            chart.area = nextArea;
            chart.perimeter = perimeter;
            chart.triangles.push_back(t);
            seg.chartOf[t] = id;

            // Its neighbours become candidates.
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t e = edges.edgeOf[t][k];
                for (uint32_t i = edges.first[e]; i < edges.first[e + 1]; ++i) {
                    const uint32_t u = edges.triangles[i];
                    if (seg.chartOf[u] >= 0 || triedStamp[u] == id) continue;
                    triedStamp[u] = id;
                    const Vec3d d = sub(centroid[u], centroid[seed]);
                    queue.push({dot(d, d), u});
                }
            }
        }
        chart.meanNormal = mean;
        sums.push_back(sum);
        bounds.push_back(bound);
        seg.charts.push_back(std::move(chart));
    }

    // The merge: smallest chart first (ties: the lower number), into the
    // neighbour with the longest shared boundary that takes it.
    std::vector<uint32_t> order(seg.charts.size());
    for (size_t c = 0; c < order.size(); ++c) order[c] = uint32_t(c);
    std::stable_sort(order.begin(), order.end(),
                     [&](uint32_t a, uint32_t b) { return seg.charts[a].area < seg.charts[b].area; });
    std::vector<char> gone(seg.charts.size(), 0);
    for (uint32_t small : order) {
        if (gone[small]) continue;
        Chart& from = seg.charts[small];
        // Shared boundary lengths per neighbouring chart, and the edges each would make bad.
        std::vector<std::pair<int32_t, double>> shared;  // (chart, length), sorted by chart
        std::vector<int32_t> refused;
        for (uint32_t t : from.triangles)
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t e = edges.edgeOf[t][k];
                const uint32_t begin = edges.first[e], end = edges.first[e + 1];
                for (uint32_t i = begin; i < end; ++i) {
                    const int32_t other = seg.chartOf[edges.triangles[i]];
                    if (other < 0 || other == int32_t(small)) continue;
                    bool seen = false;  // each neighbouring chart once per edge
                    for (uint32_t j = begin; j < i; ++j) seen = seen || seg.chartOf[edges.triangles[j]] == other;
                    if (seen) continue;
                    shared.push_back({other, edges.length[e]});
                    // The union must stay edge-manifold and oriented on e.
                    int uses = 0;
                    bool sameDirection = false;  // or a crease
                    for (uint32_t j = begin; j < end; ++j) {
                        const uint32_t u = edges.triangles[j];
                        if (seg.chartOf[u] == int32_t(small)) ++uses;
                        if (seg.chartOf[u] != other) continue;
                        ++uses;
                        if (dot(seg.triangleNormals[u], seg.triangleNormals[t]) < cosMax)
                            sameDirection = true;  // a crease
                        for (size_t l = 0; l < 3; ++l)
                            if (edges.edgeOf[u][l] == e && seg.weldedTriangles[u][l] == seg.weldedTriangles[t][k])
                                sameDirection = true;
                    }
                    if (uses > 2 || sameDirection) refused.push_back(other);
                }
            }
        std::sort(shared.begin(), shared.end());
        std::vector<std::pair<double, int32_t>> candidates;  // (-length, chart)
        for (size_t i = 0; i < shared.size();) {
            size_t j = i;
            double total = 0.0;
            for (; j < shared.size() && shared[j].first == shared[i].first; ++j) total += shared[j].second;
            if (std::find(refused.begin(), refused.end(), shared[i].first) == refused.end())
                candidates.push_back({-total, shared[i].first});
            i = j;
        }
        std::sort(candidates.begin(), candidates.end());
        for (const auto& candidate : candidates) {
            const uint32_t into = uint32_t(candidate.second);
            Chart& to = seg.charts[into];
            const Vec3d unionSum = added(sums[small], sums[into]);
            const double unionLength = length(unionSum);
            if (!(unionLength > 0.0)) continue;
            const Vec3d mean = scaled(unionSum, 1.0 / unionLength);
            // The bound as in the growth (each chart's bound plus the turn of its mean), recounted when it refuses.
            double unionBound = std::max(bounds[small] + angleDegrees(from.meanNormal, mean),
                                         bounds[into] + angleDegrees(to.meanNormal, mean));
            if (unionBound > maxAngle) {
                double worst = 1.0;
                for (uint32_t m : from.triangles) worst = std::min(worst, dot(seg.triangleNormals[m], mean));
                for (uint32_t m : to.triangles) worst = std::min(worst, dot(seg.triangleNormals[m], mean));
                if (worst < cosMax) continue;
                unionBound = std::min(degreesOfCosine(worst), maxAngle);
            }
            const double perimeter = std::max(0.0, from.perimeter + to.perimeter + 2.0 * candidate.first);
            const double unionArea = from.area + to.area;
            const double compactness = perimeter * perimeter / (4.0 * kPi * unionArea);
            const double before = to.perimeter * to.perimeter / (4.0 * kPi * to.area);
            if (compactness > options.maxCompactness && compactness > before) continue;
            for (uint32_t m : from.triangles) seg.chartOf[m] = int32_t(into);
            to.triangles.insert(to.triangles.end(), from.triangles.begin(), from.triangles.end());
            to.area = unionArea;
            to.perimeter = perimeter;
            to.meanNormal = mean;
            sums[into] = unionSum;
            bounds[into] = unionBound;
            from.triangles.clear();
            gone[small] = 1;
            ++seg.mergedCharts;
            break;
        }
    }

    // Renumber the charts left, in order; their largest angles.
    std::vector<Chart> kept;
    std::vector<int32_t> number(seg.charts.size(), -1);
    for (size_t c = 0; c < seg.charts.size(); ++c) {
        if (gone[c]) continue;
        number[c] = int32_t(kept.size());
        Chart& chart = seg.charts[c];
        double worst = 1.0;
        for (uint32_t m : chart.triangles) worst = std::min(worst, dot(seg.triangleNormals[m], chart.meanNormal));
        chart.maxNormalAngleDegrees = degreesOfCosine(worst);
        kept.push_back(std::move(chart));
    }
    for (int32_t& c : seg.chartOf)
        if (c >= 0) c = number[size_t(c)];
    seg.charts = std::move(kept);
    return seg;
}

}  // namespace octex
