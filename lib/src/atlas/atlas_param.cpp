// Atlas parameterization: planar projection, LSCM, stretch, flips and splits (atlas_param.h).
#include "octex/atlas_param.h"

#include <tbb/parallel_for.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

namespace octex {

namespace {

using Uv = std::array<double, 2>;
constexpr double kPi = 3.14159265358979323846;

Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3d added(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d normalized(const Vec3d& a) {
    const double len = length(a);
    return len > 0.0 ? scaled(a, 1.0 / len) : Vec3d{0.0, 0.0, 0.0};
}

// The chart being mapped: its triangles and, once mapped, its own vertices and UVs.
struct Piece {
    std::vector<uint32_t> triangles;
    uint32_t source = 0;
};

struct Mapped {
    ChartUv uv;
    bool flipped = false;
    bool solved = false;
};

class Mapper {
public:
    Mapper(const ChartSegmentation& seg, const ParamOptions& options) : m_seg(seg), m_options(options) {}

    // Maps one chart of the segmentation: the accepted charts, in order, and the counts.
    std::vector<ChartUv> run(uint32_t chart, Parameterization& counts) const {
        std::vector<ChartUv> done;
        std::vector<Piece> stack;  // depth first, the first half on top
        stack.push_back({m_seg.charts[chart].triangles, chart});
        while (!stack.empty()) {
            Piece piece = std::move(stack.back());
            stack.pop_back();
            const Vec3d mean = meanNormal(piece.triangles);
            double worst = 1.0;
            for (uint32_t t : piece.triangles) worst = std::min(worst, dot(m_seg.triangleNormals[t], mean));
            const bool flat = piece.triangles.size() == 1 ||
                              std::acos(std::clamp(worst, -1.0, 1.0)) * (180.0 / kPi) <= m_options.planarAngleDegrees;
            Mapped first = flat ? planar(piece, mean) : lscm(piece, mean);
            bool accepted = accept(first, counts);
            if (!accepted && !flat) {
                first = planar(piece, mean);
                accepted = accept(first, counts);
            }
            if (accepted || piece.triangles.size() == 1) {  // one triangle: planar, never refused
                (first.uv.projection == ChartProjection::Planar ? counts.planarCharts : counts.lscmCharts) += 1;
                done.push_back(std::move(first.uv));
                continue;
            }
            auto halves = split(piece);
            ++counts.splits;
            stack.push_back(std::move(halves.second));
            stack.push_back(std::move(halves.first));
        }
        return done;
    }

private:
    bool accept(const Mapped& m, Parameterization& counts) const {
        if (m.uv.projection == ChartProjection::Lscm && (m.flipped || !m.solved)) {
            ++counts.refusedLscmFlips;
            return false;
        }
        if (m.flipped || !m.solved) return false;
        if (m.uv.stretch > m_options.maxStretch) {
            ++counts.refusedStretch;
            return false;
        }
        if (foldsOver(m.uv)) {
            ++counts.refusedOverlaps;
            return false;
        }
        return true;
    }

    // Whether two UV triangles' interiors meet (by more than a rounding
    // tolerance): a uniform grid over the chart's UVs, about one triangle per
    // cell, each pair of triangles sharing cells tested once (in the cell of
    // the low corner of their boxes' intersection) by separating axes.
    static bool foldsOver(const ChartUv& uv) {
        const size_t count = uv.corners.size();
        if (count < 2) return false;
        const double tolerance = 1e-9 * std::max(uv.extent[0], uv.extent[1]);
        const double cell = std::max(std::sqrt(uv.extent[0] * uv.extent[1] / double(count)),
                                     std::max(uv.extent[0], uv.extent[1]) / 4096.0);
        if (!(cell > 0.0)) return false;
        const auto cellOf = [&](double x, size_t axis) {
            return std::min(size_t(x / cell), size_t(uv.extent[axis] / cell));
        };
        const size_t columns = cellOf(uv.extent[0], 0) + 1, rows = cellOf(uv.extent[1], 1) + 1;
        std::vector<std::array<Uv, 2>> box(count);
        std::vector<uint32_t> start(columns * rows + 1, 0), entries;
        for (int pass = 0; pass < 2; ++pass) {
            for (size_t t = 0; t < count; ++t) {
                const auto& c = uv.corners[t];
                const Uv &a = uv.uvs[c[0]], &b = uv.uvs[c[1]], &d = uv.uvs[c[2]];
                box[t][0] = {std::min({a[0], b[0], d[0]}), std::min({a[1], b[1], d[1]})};
                box[t][1] = {std::max({a[0], b[0], d[0]}), std::max({a[1], b[1], d[1]})};
                for (size_t y = cellOf(box[t][0][1], 1); y <= cellOf(box[t][1][1], 1); ++y)
                    for (size_t x = cellOf(box[t][0][0], 0); x <= cellOf(box[t][1][0], 0); ++x) {
                        if (pass == 0)
                            ++start[y * columns + x + 1];
                        else
                            entries[start[y * columns + x]++] = uint32_t(t);
                    }
            }
            if (pass == 0) {
                for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
                entries.resize(start.back());
            } else {  // the fill moved each start to the next cell's
                for (size_t i = start.size() - 1; i > 0; --i) start[i] = start[i - 1];
                start[0] = 0;
            }
        }
        for (size_t y = 0; y < rows; ++y)
            for (size_t x = 0; x < columns; ++x)
                for (uint32_t i = start[y * columns + x]; i < start[y * columns + x + 1]; ++i)
                    for (uint32_t j = i + 1; j < start[y * columns + x + 1]; ++j) {
                        const auto &p = box[entries[i]], &q = box[entries[j]];
                        const double lowX = std::max(p[0][0], q[0][0]), lowY = std::max(p[0][1], q[0][1]);
                        if (lowX > std::min(p[1][0], q[1][0]) || lowY > std::min(p[1][1], q[1][1])) continue;
                        if (cellOf(lowX, 0) != x || cellOf(lowY, 1) != y) continue;
                        if (interiorsMeet(uv, entries[i], entries[j], tolerance)) return true;
                    }
        return false;
    }

    // Separating axes: the six edge normals; touching (within the tolerance) is not meeting.
    static bool interiorsMeet(const ChartUv& uv, uint32_t s, uint32_t t, double tolerance) {
        const std::array<Uv, 3> a{uv.uvs[uv.corners[s][0]], uv.uvs[uv.corners[s][1]], uv.uvs[uv.corners[s][2]]};
        const std::array<Uv, 3> b{uv.uvs[uv.corners[t][0]], uv.uvs[uv.corners[t][1]], uv.uvs[uv.corners[t][2]]};
        for (const auto* triangle : {&a, &b})
            for (size_t e = 0; e < 3; ++e) {
                const Uv& p = (*triangle)[e];
                const Uv& q = (*triangle)[(e + 1) % 3];
                const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
                const Uv n{{(p[1] - q[1]) / len, (q[0] - p[0]) / len}};
                double aLo = std::numeric_limits<double>::infinity(), aHi = -aLo, bLo = aLo, bHi = -aLo;
                for (size_t k = 0; k < 3; ++k) {
                    const double pa = n[0] * a[k][0] + n[1] * a[k][1], pb = n[0] * b[k][0] + n[1] * b[k][1];
                    aLo = std::min(aLo, pa);
                    aHi = std::max(aHi, pa);
                    bLo = std::min(bLo, pb);
                    bHi = std::max(bHi, pb);
                }
                if (aHi - bLo <= tolerance || bHi - aLo <= tolerance) return false;
            }
        return true;
    }

    Vec3d meanNormal(const std::vector<uint32_t>& triangles) const {
        Vec3d sum{{0.0, 0.0, 0.0}};
        for (uint32_t t : triangles) sum = added(sum, scaled(m_seg.triangleNormals[t], area(t)));
        return normalized(sum);
    }

    double area(uint32_t t) const {
        const auto& w = m_seg.weldedTriangles[t];
        return triangleArea(m_seg.weldedPositions[w[0]], m_seg.weldedPositions[w[1]], m_seg.weldedPositions[w[2]]);
    }

    Vec3d centroid(uint32_t t) const {
        const auto& w = m_seg.weldedTriangles[t];
        return scaled(added(added(m_seg.weldedPositions[w[0]], m_seg.weldedPositions[w[1]]),
                            m_seg.weldedPositions[w[2]]),
                      1.0 / 3.0);
    }

    // The chart's own vertices (in order of first use) and corners.
    void localVertices(const Piece& piece, ChartUv& uv) const {
        std::unordered_map<uint32_t, uint32_t> local;
        local.reserve(piece.triangles.size() * 2);
        uv.triangles = piece.triangles;
        uv.sourceChart = piece.source;
        uv.corners.resize(piece.triangles.size());
        for (size_t i = 0; i < piece.triangles.size(); ++i)
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t w = m_seg.weldedTriangles[piece.triangles[i]][k];
                const auto it = local.emplace(w, uint32_t(uv.vertices.size()));
                if (it.second) uv.vertices.push_back(w);
                uv.corners[i][k] = it.first->second;
            }
    }

    // The plane frame of a unit normal (atlas_param.h).
    static std::pair<Vec3d, Vec3d> frame(const Vec3d& n) {
        size_t axis = 0;
        for (size_t a = 1; a < 3; ++a)
            if (std::abs(n[a]) < std::abs(n[axis])) axis = a;
        Vec3d unit{{0.0, 0.0, 0.0}};
        unit[axis] = 1.0;
        const Vec3d e1 = normalized(cross(unit, n));
        return {e1, cross(n, e1)};
    }

    Mapped planar(const Piece& piece, const Vec3d& mean) const {
        Mapped m;
        m.uv.projection = ChartProjection::Planar;
        localVertices(piece, m.uv);
        const auto axes = frame(mean);
        m.uv.uvs.resize(m.uv.vertices.size());
        for (size_t v = 0; v < m.uv.vertices.size(); ++v) {
            const Vec3d& p = m_seg.weldedPositions[m.uv.vertices[v]];
            m.uv.uvs[v] = {dot(p, axes.first), dot(p, axes.second)};
        }
        m.solved = true;
        finish(m);
        return m;
    }

    Mapped lscm(const Piece& piece, const Vec3d& mean) const {
        Mapped m;
        m.uv.projection = ChartProjection::Lscm;
        localVertices(piece, m.uv);
        const size_t vertexCount = m.uv.vertices.size();
        const auto position = [&](size_t v) -> const Vec3d& { return m_seg.weldedPositions[m.uv.vertices[v]]; };

        // The pins, in the planar projection: farthest from vertex 0, then farthest from that one.
        const auto axes = frame(mean);
        const auto project = [&](size_t v) -> Uv {
            return {dot(position(v), axes.first), dot(position(v), axes.second)};
        };
        std::vector<Uv> projected(vertexCount);
        for (size_t v = 0; v < vertexCount; ++v) projected[v] = project(v);
        const auto farthest = [&](size_t from) {
            size_t best = from;
            double bestDistance = 0.0;
            for (size_t v = 0; v < vertexCount; ++v) {
                const double du = projected[v][0] - projected[from][0], dv = projected[v][1] - projected[from][1];
                if (du * du + dv * dv > bestDistance) {
                    bestDistance = du * du + dv * dv;
                    best = v;
                }
            }
            return best;
        };
        const size_t pinA = farthest(0), pinB = farthest(pinA);
        if (pinA == pinB) return m;  // not solved

        // Unknowns: u then v of every free vertex.
        std::vector<int> column(vertexCount, -1);
        int freeCount = 0;
        for (size_t v = 0; v < vertexCount; ++v)
            if (v != pinA && v != pinB) column[v] = freeCount++;
        std::vector<Uv> pinned(vertexCount, {0.0, 0.0});
        pinned[pinA] = projected[pinA];
        pinned[pinB] = projected[pinB];

        // Rows: per triangle, Re and Im of sum_j W_j (u_j + i v_j) / sqrt(2 area) = 0,
        // with W_j = X_{j+2} - X_{j+1} in the triangle's own frame.
        using Triplet = Eigen::Triplet<double>;
        std::vector<Triplet> entries;
        entries.reserve(piece.triangles.size() * 12);
        std::vector<double> rhs(piece.triangles.size() * 2, 0.0);
        for (size_t i = 0; i < piece.triangles.size(); ++i) {
            const auto& c = m.uv.corners[i];
            const Vec3d p0 = position(c[0]), p1 = position(c[1]), p2 = position(c[2]);
            const Vec3d n = m_seg.triangleNormals[piece.triangles[i]];
            const Vec3d e1 = normalized(sub(p1, p0));
            const Vec3d e2 = cross(n, e1);
            const std::array<Uv, 3> x{
                {{0.0, 0.0}, {length(sub(p1, p0)), 0.0}, {dot(sub(p2, p0), e1), dot(sub(p2, p0), e2)}}};
            const double weight = 1.0 / std::sqrt(2.0 * area(piece.triangles[i]));
            for (size_t j = 0; j < 3; ++j) {
                const Uv& from = x[(j + 1) % 3];
                const Uv& to = x[(j + 2) % 3];
                const double a = (to[0] - from[0]) * weight, b = (to[1] - from[1]) * weight;
                const size_t v = c[j];
                const int row = int(2 * i);
                // Re: a u - b v; Im: b u + a v.
                if (column[v] >= 0) {
                    entries.emplace_back(row, column[v], a);
                    entries.emplace_back(row, freeCount + column[v], -b);
                    entries.emplace_back(row + 1, column[v], b);
                    entries.emplace_back(row + 1, freeCount + column[v], a);
                } else {
                    rhs[size_t(row)] -= a * pinned[v][0] - b * pinned[v][1];
                    rhs[size_t(row) + 1] -= b * pinned[v][0] + a * pinned[v][1];
                }
            }
        }
        using Matrix = Eigen::SparseMatrix<double>;
        Matrix a(Eigen::Index(rhs.size()), Eigen::Index(2 * freeCount));
        a.setFromTriplets(entries.begin(), entries.end());
        const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), Eigen::Index(rhs.size()));
        const Matrix normal = a.transpose() * a;
        const Eigen::VectorXd atb = a.transpose() * b;
        Eigen::SimplicialLDLT<Matrix> solver(normal);
        if (solver.info() != Eigen::Success) return m;
        const Eigen::VectorXd x = solver.solve(atb);
        if (solver.info() != Eigen::Success || !x.allFinite()) return m;
        m.uv.uvs.resize(vertexCount);
        for (size_t v = 0; v < vertexCount; ++v)
            m.uv.uvs[v] = column[v] < 0 ? pinned[v] : Uv{x[column[v]], x[freeCount + column[v]]};
        m.solved = true;
        finish(m);
        return m;
    }

    // Flips, scale to the surface area, stretch, the move to u, v >= 0.
    void finish(Mapped& m) const {
        ChartUv& uv = m.uv;
        double surface = 0.0, flat = 0.0;
        for (size_t i = 0; i < uv.triangles.size(); ++i) {
            const auto& c = uv.corners[i];
            const double s = signedUvArea(uv.uvs[c[0]], uv.uvs[c[1]], uv.uvs[c[2]]);
            if (!(s > 0.0)) m.flipped = true;
            flat += 0.5 * s;
            surface += area(uv.triangles[i]);
        }
        uv.area = surface;
        if (!(flat > 0.0) || !std::isfinite(flat)) {
            m.flipped = true;
            uv.stretch = std::numeric_limits<double>::infinity();
            return;
        }
        const double scale = std::sqrt(surface / flat);
        Uv lo{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
        for (const Uv& q : uv.uvs) lo = {std::min(lo[0], q[0]), std::min(lo[1], q[1])};
        uv.extent = {0.0, 0.0};
        for (Uv& q : uv.uvs) {
            q = {(q[0] - lo[0]) * scale, (q[1] - lo[1]) * scale};
            uv.extent = {std::max(uv.extent[0], q[0]), std::max(uv.extent[1], q[1])};
        }
        double sum = 0.0;
        uv.maxAnisotropy = 1.0;
        for (size_t i = 0; i < uv.triangles.size(); ++i) {
            const auto& w = m_seg.weldedTriangles[uv.triangles[i]];
            const auto& c = uv.corners[i];
            const auto sigma = uvToSurfaceSingularValues({m_seg.weldedPositions[w[0]], m_seg.weldedPositions[w[1]],
                                                          m_seg.weldedPositions[w[2]]},
                                                         {uv.uvs[c[0]], uv.uvs[c[1]], uv.uvs[c[2]]});
            sum += area(uv.triangles[i]) * 0.5 * (sigma[0] * sigma[0] + sigma[1] * sigma[1]);
            uv.maxAnisotropy = std::max(uv.maxAnisotropy,
                                        sigma[1] > 0.0 ? sigma[0] / sigma[1] : std::numeric_limits<double>::infinity());
        }
        uv.stretch = std::sqrt(sum / surface);
        if (!std::isfinite(uv.stretch)) m.flipped = true;
    }

    // Two halves by a two-source Dijkstra over the edges (atlas_param.h).
    std::pair<Piece, Piece> split(const Piece& piece) const {
        const size_t count = piece.triangles.size();
        std::vector<Vec3d> centre(count);
        Vec3d middle{{0.0, 0.0, 0.0}};
        double total = 0.0;
        for (size_t i = 0; i < count; ++i) {
            centre[i] = centroid(piece.triangles[i]);
            middle = added(middle, scaled(centre[i], area(piece.triangles[i])));
            total += area(piece.triangles[i]);
        }
        middle = scaled(middle, 1.0 / total);
        const auto farthest = [&](const Vec3d& from, size_t skip) {
            size_t best = skip == 0 ? 1 : 0;
            double bestDistance = -1.0;
            for (size_t i = 0; i < count; ++i) {
                if (i == skip) continue;
                const Vec3d d = sub(centre[i], from);
                if (dot(d, d) > bestDistance) {
                    bestDistance = dot(d, d);
                    best = i;
                }
            }
            return best;
        };
        const size_t seedA = farthest(middle, count), seedB = farthest(centre[seedA], seedA);

        // Edge adjacency inside the piece.
        std::vector<std::pair<uint64_t, uint32_t>> edges;
        edges.reserve(count * 3);
        for (size_t i = 0; i < count; ++i) {
            const auto& w = m_seg.weldedTriangles[piece.triangles[i]];
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t a = w[k], b = w[(k + 1) % 3];
                edges.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(i)});
            }
        }
        std::sort(edges.begin(), edges.end());
        std::vector<std::vector<uint32_t>> neighbours(count);
        for (size_t i = 0; i < edges.size();) {
            size_t j = i;
            while (j < edges.size() && edges[j].first == edges[i].first) ++j;
            for (size_t x = i; x < j; ++x)
                for (size_t y = i; y < j; ++y)
                    if (x != y) neighbours[edges[x].second].push_back(edges[y].second);
            i = j;
        }

        std::vector<double> distance(count, std::numeric_limits<double>::infinity());
        std::vector<int> side(count, -1);
        using Entry = std::pair<double, std::pair<uint32_t, int>>;  // (distance, (index, side))
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
        distance[seedA] = 0.0;
        distance[seedB] = 0.0;
        queue.push({0.0, {uint32_t(seedA), 0}});
        queue.push({0.0, {uint32_t(seedB), 1}});
        while (!queue.empty()) {
            const Entry e = queue.top();
            queue.pop();
            const uint32_t i = e.second.first;
            if (side[i] >= 0) continue;
            side[i] = e.second.second;
            for (uint32_t j : neighbours[i]) {
                if (side[j] >= 0) continue;
                const double d = e.first + length(sub(centre[i], centre[j]));
                if (d <= distance[j]) {
                    distance[j] = d;
                    queue.push({d, {j, side[i]}});
                }
            }
        }
        std::pair<Piece, Piece> halves;
        halves.first.source = halves.second.source = piece.source;
        for (size_t i = 0; i < count; ++i)  // unreached (not edge-connected): the first half
            (side[i] == 1 ? halves.second : halves.first).triangles.push_back(piece.triangles[i]);
        return halves;
    }

    const ChartSegmentation& m_seg;
    const ParamOptions& m_options;
};

}  // namespace

double signedUvArea(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
}

std::array<double, 2> uvToSurfaceSingularValues(const std::array<Vec3d, 3>& p,
                                                const std::array<std::array<double, 2>, 3>& q) {
    const double twiceArea = signedUvArea(q[0], q[1], q[2]);
    if (!(std::abs(twiceArea) > 0.0)) {
        const double inf = std::numeric_limits<double>::infinity();
        return {inf, inf};
    }
    // Sander et al. 2001: the partial derivatives of the affine map along u and v.
    Vec3d ss{{0.0, 0.0, 0.0}}, st{{0.0, 0.0, 0.0}};
    for (size_t j = 0; j < 3; ++j) {
        const auto& next = q[(j + 1) % 3];
        const auto& prev = q[(j + 2) % 3];
        ss = added(ss, scaled(p[j], (next[1] - prev[1]) / twiceArea));
        st = added(st, scaled(p[j], (prev[0] - next[0]) / twiceArea));
    }
    const double a = dot(ss, ss), b = dot(ss, st), c = dot(st, st);
    const double root = std::sqrt((a - c) * (a - c) + 4.0 * b * b);
    return {std::sqrt(0.5 * (a + c + root)), std::sqrt(std::max(0.0, 0.5 * (a + c - root)))};
}

Result<Parameterization> parameterizeCharts(const ChartSegmentation& segmentation, const ParamOptions& options) {
    if (!(options.maxStretch >= 1.0)) return invalidArgument("parameterize: maxStretch must be at least 1");
    if (!(options.planarAngleDegrees >= 0.0 && options.planarAngleDegrees < 90.0))
        return invalidArgument("parameterize: planarAngleDegrees must be in [0, 90)");
    const size_t triangleCount = segmentation.weldedTriangles.size();
    if (segmentation.chartOf.size() != triangleCount || segmentation.triangleNormals.size() != triangleCount)
        return internalError("parameterize: the segmentation's triangle arrays differ in size");
    for (size_t c = 0; c < segmentation.charts.size(); ++c) {
        if (segmentation.charts[c].triangles.empty())
            return internalError("parameterize: chart " + std::to_string(c) + " has no triangle");
        for (uint32_t t : segmentation.charts[c].triangles)
            if (t >= triangleCount || segmentation.chartOf[t] != int32_t(c))
                return internalError("parameterize: chart " + std::to_string(c) + " names triangle " +
                                     std::to_string(t) + " that is not its own");
    }

    const Mapper mapper(segmentation, options);
    const size_t chartCount = segmentation.charts.size();
    std::vector<std::vector<ChartUv>> mapped(chartCount);
    std::vector<Parameterization> counts(chartCount);
    tbb::parallel_for(size_t(0), chartCount, [&](size_t c) { mapped[c] = mapper.run(uint32_t(c), counts[c]); });

    Parameterization out;
    out.chartOf.assign(triangleCount, -1);
    double sum = 0.0, area = 0.0;
    for (size_t c = 0; c < chartCount; ++c) {
        out.planarCharts += counts[c].planarCharts;
        out.lscmCharts += counts[c].lscmCharts;
        out.splits += counts[c].splits;
        out.refusedLscmFlips += counts[c].refusedLscmFlips;
        out.refusedStretch += counts[c].refusedStretch;
        out.refusedOverlaps += counts[c].refusedOverlaps;
        for (ChartUv& uv : mapped[c]) {
            for (uint32_t t : uv.triangles) out.chartOf[t] = int32_t(out.charts.size());
            out.maxStretch = std::max(out.maxStretch, uv.stretch);
            sum += uv.area * uv.stretch * uv.stretch;
            area += uv.area;
            out.charts.push_back(std::move(uv));
        }
    }
    out.meanStretch = area > 0.0 ? std::sqrt(sum / area) : 1.0;
    return out;
}

}  // namespace octex
