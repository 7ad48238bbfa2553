// Atlas baking: where each texel of a chart reads the texture, then the look-ups (atlas_bake.h).
#include "octex/atlas_bake.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "texel_raster.h"

namespace octex {

namespace {

using atlas::TexelPoint;
using atlas::TexelTriangle;
using Barycentric = std::array<double, 3>;

Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3d added(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

/// The welded triangles of each welded edge, for finding a chart edge's neighbour.
class EdgeTriangles {
public:
    explicit EdgeTriangles(const ChartSegmentation& s) {
        m_entries.reserve(s.weldedTriangles.size() * 3);
        for (size_t t = 0; t < s.weldedTriangles.size(); ++t) {
            if (s.chartOf[t] < 0) continue;
            const auto& w = s.weldedTriangles[t];
            for (int e = 0; e < 3; ++e) m_entries.push_back({key(w[size_t(e)], w[size_t((e + 1) % 3)]), uint32_t(t)});
        }
        std::sort(m_entries.begin(), m_entries.end());
    }
    static uint64_t key(uint32_t a, uint32_t b) {
        if (a > b) std::swap(a, b);
        return (uint64_t(a) << 32) | b;
    }
    /// The triangles on edge (a, b), in increasing order.
    std::pair<const std::pair<uint64_t, uint32_t>*, const std::pair<uint64_t, uint32_t>*> on(uint32_t a,
                                                                                             uint32_t b) const {
        const uint64_t k = key(a, b);
        auto first = std::lower_bound(m_entries.begin(), m_entries.end(), std::make_pair(k, uint32_t(0)));
        auto last = std::upper_bound(first, m_entries.end(), std::make_pair(k, std::numeric_limits<uint32_t>::max()));
        return {m_entries.data() + (first - m_entries.begin()), m_entries.data() + (last - m_entries.begin())};
    }

private:
    std::vector<std::pair<uint64_t, uint32_t>> m_entries;
};

/// One chart triangle's affine map from texel space onto the surface.
struct TriangleMap {
    TexelTriangle texel;
    std::array<Vec3d, 3> surface;
    double inverse[2][2] = {{0.0, 0.0}, {0.0, 0.0}};  // texel offset from corner 0 -> (λ1, λ2)

    TriangleMap(const TexelTriangle& t, const std::array<Vec3d, 3>& p) : texel(t), surface(p) {
        const double a = t[1][0] - t[0][0], b = t[2][0] - t[0][0];
        const double c = t[1][1] - t[0][1], d = t[2][1] - t[0][1];
        const double det = a * d - b * c;
        if (det != 0.0) {
            inverse[0][0] = d / det, inverse[0][1] = -b / det;
            inverse[1][0] = -c / det, inverse[1][1] = a / det;
        }
    }
    Barycentric barycentric(const TexelPoint& q) const {
        const double dx = q[0] - texel[0][0], dy = q[1] - texel[0][1];
        const double l1 = inverse[0][0] * dx + inverse[0][1] * dy;
        const double l2 = inverse[1][0] * dx + inverse[1][1] * dy;
        return {1.0 - l1 - l2, l1, l2};
    }
    Vec3d point(const Barycentric& b) const {
        return added(added(scaled(surface[0], b[0]), scaled(surface[1], b[1])), scaled(surface[2], b[2]));
    }
    /// The surface offset of a texel-space offset (the map's linear part).
    Vec3d offset(const TexelPoint& d) const {
        const double l1 = inverse[0][0] * d[0] + inverse[0][1] * d[1];
        const double l2 = inverse[1][0] * d[0] + inverse[1][1] * d[1];
        return added(scaled(sub(surface[1], surface[0]), l1), scaled(sub(surface[2], surface[0]), l2));
    }
};

/// The nearest point of a texel-space triangle to a point.
struct NearestPoint {
    double distance2 = std::numeric_limits<double>::infinity();
    TexelPoint point{{0.0, 0.0}};
    int edge = -1;  ///< the edge (corners e, e + 1) it lies inside of; -1 inside the triangle or at a corner
};

NearestPoint nearestOnTriangle(const TriangleMap& m, const TexelPoint& c) {
    const Barycentric b = m.barycentric(c);
    NearestPoint best;
    if (b[0] >= 0.0 && b[1] >= 0.0 && b[2] >= 0.0) {
        best.distance2 = 0.0, best.point = c;
        return best;
    }
    for (int e = 0; e < 3; ++e) {
        const TexelPoint& a = m.texel[size_t(e)];
        const TexelPoint& z = m.texel[size_t((e + 1) % 3)];
        const double ex = z[0] - a[0], ey = z[1] - a[1];
        const double len2 = ex * ex + ey * ey;
        double s = len2 > 0.0 ? ((c[0] - a[0]) * ex + (c[1] - a[1]) * ey) / len2 : 0.0;
        s = std::clamp(s, 0.0, 1.0);
        const TexelPoint q{{a[0] + s * ex, a[1] + s * ey}};
        const double d2 = (c[0] - q[0]) * (c[0] - q[0]) + (c[1] - q[1]) * (c[1] - q[1]);
        if (d2 < best.distance2) {
            best.distance2 = d2, best.point = q;
            best.edge = (s > 0.0 && s < 1.0) ? e : -1;
        }
    }
    return best;
}

/// The point of surface triangle (a, b, c) nearest to p (Ericson's regions).
Vec3d nearestOnSurfaceTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const Vec3d bp = sub(p, b);
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return added(a, scaled(ab, d1 / (d1 - d3)));
    const Vec3d cp = sub(p, c);
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return added(a, scaled(ac, d2 / (d2 - d6)));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return added(b, scaled(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
    const double denom = 1.0 / (va + vb + vc);
    return added(a, added(scaled(ab, vb * denom), scaled(ac, vc * denom)));
}

/// A texel to look up: where in the maps, where on the surface.
struct TexelRead {
    uint32_t map = 0;
    uint32_t x = 0, y = 0;
    AtlasTexel kind = AtlasTexel::Empty;
    Vec3d point{{0.0, 0.0, 0.0}};
    /// The surface area it stands for: its triangle's over the texel centres
    /// the triangle holds; 0 off the triangles' centres.
    double area = 0.0;
};

struct ChartReads {
    std::vector<TexelRead> reads;
    Status status = Status::ok();
};

class ChartBaker {
public:
    ChartBaker(const ChartSegmentation& s, const Parameterization& param, const Packing& packing,
               const EdgeTriangles& edges)
        : m_seg(s), m_param(param), m_packing(packing), m_edges(edges) {}

    /// The texels chart c reads and where.
    ChartReads reads(uint32_t c) const;

private:
    /// The surface point a texel outside the chart's triangles reads (atlas_bake.h).
    Vec3d outsidePoint(uint32_t c, const TriangleMap& m, uint32_t k, const NearestPoint& n,
                       const TexelPoint& centre) const;

    const ChartSegmentation& m_seg;
    const Parameterization& m_param;
    const Packing& m_packing;
    const EdgeTriangles& m_edges;
};

Vec3d ChartBaker::outsidePoint(uint32_t c, const TriangleMap& m, uint32_t k, const NearestPoint& n,
                               const TexelPoint& centre) const {
    const Vec3d onChart = m.point(m.barycentric(n.point));
    if (n.edge < 0) return onChart;
    const ChartUv& chart = m_param.charts[c];
    const uint32_t wa = chart.vertices[chart.corners[k][size_t(n.edge)]];
    const uint32_t wb = chart.vertices[chart.corners[k][size_t((n.edge + 1) % 3)]];
    const auto [first, last] = m_edges.on(wa, wb);
    int64_t neighbour = -1;
    for (auto it = first; it != last; ++it) {
        const int32_t other = m_param.chartOf[it->second];
        if (other == int32_t(c)) {
            if (it->second != chart.triangles[k]) return onChart;  // an edge inside the chart
            continue;
        }
        if (other >= 0 && neighbour < 0) neighbour = it->second;
    }
    if (neighbour < 0) return onChart;  // an open boundary
    const auto& w = m_seg.weldedTriangles[size_t(neighbour)];
    uint32_t apex = w[0];
    for (uint32_t v : w)
        if (v != wa && v != wb) apex = v;
    const Vec3d& pa = m_seg.weldedPositions[wa];
    const Vec3d& pb = m_seg.weldedPositions[wb];
    const Vec3d along = sub(pb, pa);
    const double along2 = dot(along, along);
    if (!(along2 > 0.0)) return onChart;
    const Vec3d toApex = sub(m_seg.weldedPositions[apex], pa);
    const Vec3d away = sub(toApex, scaled(along, dot(toApex, along) / along2));
    const double awayLength = length(away);
    if (!(awayLength > 0.0)) return onChart;
    const double distance = length(m.offset({{centre[0] - n.point[0], centre[1] - n.point[1]}}));
    const Vec3d unfolded = added(onChart, scaled(away, distance / awayLength));
    return nearestOnSurfaceTriangle(unfolded, m_seg.weldedPositions[w[0]], m_seg.weldedPositions[w[1]],
                                    m_seg.weldedPositions[w[2]]);
}

ChartReads ChartBaker::reads(uint32_t c) const {
    ChartReads out;
    const ChartUv& chart = m_param.charts[c];
    const PackedChart& packed = m_packing.charts[c];
    const auto& box = packed.box;
    if (box[0] >= box[2] || box[1] >= box[3] || box[2] > m_packing.size || box[3] > m_packing.size) {
        out.status = invalidArgument("atlas bake: chart " + std::to_string(c) + " has a box outside its map");
        return out;
    }
    const int64_t x0 = box[0], y0 = box[1];
    const size_t width = box[2] - box[0], height = box[3] - box[1];
    const size_t texels = width * height;

    std::vector<TriangleMap> maps;
    maps.reserve(chart.corners.size());
    for (const auto& corners : chart.corners) {
        TexelTriangle t;
        std::array<Vec3d, 3> p;
        for (int i = 0; i < 3; ++i) {
            t[size_t(i)] = packed.texels[corners[size_t(i)]];
            p[size_t(i)] = m_seg.weldedPositions[chart.vertices[corners[size_t(i)]]];
        }
        maps.emplace_back(t, p);
    }

    // The footprint: every texel a triangle meets, the triangles meeting it,
    // and the first triangle holding its centre.
    std::vector<std::pair<uint32_t, uint32_t>> met;  // (texel, triangle)
    std::vector<int32_t> inside(texels, -1);
    for (uint32_t k = 0; k < maps.size(); ++k) {
        bool outsideBox = false;
        atlas::forEachTexelRow(maps[k].texel, [&](int64_t y, int64_t xFirst, int64_t xLast) {
            if (y < y0 || xFirst < x0 || y >= int64_t(box[3]) || xLast >= int64_t(box[2])) {
                outsideBox = true;
                return;
            }
            for (int64_t x = xFirst; x <= xLast; ++x) {
                const uint32_t i = uint32_t(size_t(y - y0) * width + size_t(x - x0));
                met.push_back({i, k});
                if (inside[i] >= 0) continue;
                const Barycentric b = maps[k].barycentric({{double(x) + 0.5, double(y) + 0.5}});
                if (b[0] >= 0.0 && b[1] >= 0.0 && b[2] >= 0.0) inside[i] = int32_t(k);
            }
        });
        if (outsideBox) {
            out.status =
                invalidArgument("atlas bake: chart " + std::to_string(c) + " has a triangle outside its packed box");
            return out;
        }
    }
    // By texel, each texel's triangles in increasing order (a counting sort: met is in triangle order).
    std::vector<uint32_t> metStart(texels + 1, 0);
    for (const auto& [i, k] : met) ++metStart[i + 1];
    for (size_t i = 0; i < texels; ++i) metStart[i + 1] += metStart[i];
    std::vector<uint32_t> metTriangles(met.size());
    {
        std::vector<uint32_t> fill(metStart.begin(), metStart.end() - 1);
        for (const auto& [i, k] : met) metTriangles[fill[i]++] = k;
    }

    // Rings: 0 in the footprint, r for a texel r texels (Chebyshev) from it, up to the padding.
    constexpr uint32_t kFar = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> ring(texels, kFar);
    std::vector<uint32_t> frontier, next;
    for (uint32_t i = 0; i < texels; ++i)
        if (metStart[i + 1] > metStart[i]) ring[i] = 0, frontier.push_back(i);
    for (uint32_t r = 1; r <= m_packing.padding && !frontier.empty(); ++r) {
        next.clear();
        for (uint32_t i : frontier) {
            const int64_t x = i % width, y = i / width;
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dx = -1; dx <= 1; ++dx) {
                    const int64_t nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= int64_t(width) || ny >= int64_t(height)) continue;
                    const uint32_t j = uint32_t(size_t(ny) * width + size_t(nx));
                    if (ring[j] == kFar) ring[j] = r, next.push_back(j);
                }
        }
        std::sort(next.begin(), next.end());
        frontier.swap(next);
    }

    // The nearest triangle of every texel off the triangles' centres, ring by
    // ring: candidates are the triangles meeting its 3×3 neighbourhood and the
    // nearest triangles of its neighbours one ring in.
    std::vector<int32_t> nearest(inside);
    // The texels within the padding by ring, in row order within a ring (a counting sort).
    std::vector<uint32_t> ringStart(size_t(m_packing.padding) + 2, 0);
    for (uint32_t r : ring)
        if (r != kFar) ++ringStart[size_t(r) + 1];
    for (size_t r = 1; r < ringStart.size(); ++r) ringStart[r] += ringStart[r - 1];
    std::vector<uint32_t> order(ringStart.back());
    for (uint32_t i = 0; i < texels; ++i)
        if (ring[i] != kFar) order[ringStart[ring[i]]++] = i;
    std::vector<uint32_t> centres(maps.size(), 0);
    for (int32_t k : inside)
        if (k >= 0) ++centres[size_t(k)];
    std::vector<uint32_t> candidates;
    out.reads.reserve(texels);
    for (uint32_t i : order) {
        const int64_t x = i % width, y = i / width;
        TexelRead read;
        read.map = packed.map;
        read.x = uint32_t(x0 + x), read.y = uint32_t(y0 + y);
        read.kind = ring[i] == 0 ? AtlasTexel::Footprint : AtlasTexel::Gutter;
        const TexelPoint centre{{double(read.x) + 0.5, double(read.y) + 0.5}};
        if (inside[i] >= 0) {
            const TriangleMap& m = maps[size_t(inside[i])];
            read.point = m.point(m.barycentric(centre));
            read.area = triangleArea(m.surface[0], m.surface[1], m.surface[2]) / centres[size_t(inside[i])];
            out.reads.push_back(read);
            continue;
        }
        candidates.clear();
        for (int64_t dy = -1; dy <= 1; ++dy)
            for (int64_t dx = -1; dx <= 1; ++dx) {
                const int64_t nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= int64_t(width) || ny >= int64_t(height)) continue;
                const uint32_t j = uint32_t(size_t(ny) * width + size_t(nx));
                for (uint32_t e = metStart[j]; e < metStart[j + 1]; ++e) candidates.push_back(metTriangles[e]);
                if (ring[j] < ring[i] && nearest[j] >= 0) candidates.push_back(uint32_t(nearest[j]));
            }
        if (candidates.empty()) continue;  // cannot happen: every ring touches the one before
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        NearestPoint best;
        uint32_t bestTriangle = 0;
        for (uint32_t k : candidates) {
            const NearestPoint n = nearestOnTriangle(maps[k], centre);
            if (n.distance2 < best.distance2) best = n, bestTriangle = k;
        }
        nearest[i] = int32_t(bestTriangle);
        read.point = outsidePoint(c, maps[bestTriangle], bestTriangle, best, centre);
        out.reads.push_back(read);
    }
    return out;  // in ring order: sampleBatch visits the points in an order of its own
}

Status checkInputs(const ChartSegmentation& s, const Parameterization& param, const Packing& packing,
                   uint32_t channels) {
    auto refuse = [](const std::string& what) { return invalidArgument("atlas bake: " + what); };
    if (packing.charts.size() != param.charts.size())
        return refuse("the packing has " + std::to_string(packing.charts.size()) + " charts, the parameterization " +
                      std::to_string(param.charts.size()));
    if (param.chartOf.size() != s.weldedTriangles.size() || s.chartOf.size() != s.weldedTriangles.size())
        return refuse("the parameterization is not of this segmentation");
    if (packing.size == 0 || packing.mapCount == 0 || !(packing.texelsPerUnit > 0.0))
        return refuse("the packing has no maps or no density");
    if (uint64_t(packing.size) * packing.size * channels > (uint64_t(1) << 34))
        return refuse("maps of " + std::to_string(packing.size) + " texels are too large to bake in memory");
    for (size_t c = 0; c < param.charts.size(); ++c) {
        const ChartUv& chart = param.charts[c];
        const PackedChart& packed = packing.charts[c];
        if (packed.texels.size() != chart.uvs.size() || packed.map >= packing.mapCount)
            return refuse("chart " + std::to_string(c) + " is not packed as it was parameterized");
        for (uint32_t v : chart.vertices)
            if (v >= s.weldedPositions.size()) return refuse("chart " + std::to_string(c) + " names a missing vertex");
        for (uint32_t t : chart.triangles)
            if (t >= s.weldedTriangles.size())
                return refuse("chart " + std::to_string(c) + " names a missing triangle");
        for (const auto& corners : chart.corners)
            for (uint32_t v : corners)
                if (v >= chart.vertices.size())
                    return refuse("chart " + std::to_string(c) + " has a corner past its vertices");
    }
    return Status::ok();
}

}  // namespace

Result<AtlasBake> bakeAtlas(const TextureAccess& texture, const ChartSegmentation& segmentation,
                            const Parameterization& param, const Packing& packing, const AtlasBakeOptions& options) {
    const uint32_t channels = texture.info().layout.channels;
    OCTEX_RETURN_IF_ERROR(checkInputs(segmentation, param, packing, channels));

    AtlasBake bake;
    bake.size = packing.size;
    bake.channels = channels;
    const size_t mapTexels = size_t(packing.size) * packing.size;
    bake.maps.assign(packing.mapCount, std::vector<float>(mapTexels * channels, 0.0f));
    bake.kinds.assign(packing.mapCount, std::vector<AtlasTexel>(mapTexels, AtlasTexel::Empty));
    for (const ChartUv& chart : param.charts) bake.surfaceArea += chart.area;

    const EdgeTriangles edges(segmentation);
    const ChartBaker baker(segmentation, param, packing, edges);
    BatchOptions batch;
    batch.width = 1.0 / packing.texelsPerUnit;

    uint64_t totalTexels = 0, doneTexels = 0;
    for (const PackedChart& p : packing.charts) totalTexels += uint64_t(p.box[2] - p.box[0]) * (p.box[3] - p.box[1]);
    // Charts in groups of about this many box texels: the reads of one group
    // are held at a time.
    constexpr uint64_t kGroupTexels = uint64_t(1) << 21;
    std::vector<ChartReads> group;
    std::vector<double> points;
    std::vector<float> values;
    for (size_t first = 0; first < param.charts.size();) {
        size_t last = first;
        uint64_t texels = 0;
        while (last < param.charts.size() && (last == first || texels < kGroupTexels)) {
            const auto& b = packing.charts[last].box;
            texels += uint64_t(b[2] > b[0] ? b[2] - b[0] : 0) * (b[3] > b[1] ? b[3] - b[1] : 0);
            ++last;
        }
        group.assign(last - first, {});
        tbb::parallel_for(size_t(first), last, [&](size_t c) { group[c - first] = baker.reads(uint32_t(c)); });
        size_t reads = 0;
        for (const ChartReads& r : group) {
            OCTEX_RETURN_IF_ERROR(r.status);
            reads += r.reads.size();
        }
        points.resize(reads * 3);
        size_t n = 0;
        for (const ChartReads& r : group)
            for (const TexelRead& read : r.reads) {
                for (int a = 0; a < 3; ++a) points[n * 3 + size_t(a)] = read.point[size_t(a)];
                ++n;
            }
        values.resize(reads * channels);
        OCTEX_RETURN_IF_ERROR(sampleBatch(texture, points.data(), reads, options.filter, values.data(), batch));
        n = 0;
        for (const ChartReads& r : group)
            for (const TexelRead& read : r.reads) {
                const size_t texel = size_t(read.y) * packing.size + read.x;
                const float* value = values.data() + n * channels;
                ++n;
                bake.kinds[read.map][texel] = read.kind;
                (read.kind == AtlasTexel::Footprint ? bake.footprintTexels : bake.gutterTexels) += 1;
                if (std::isnan(value[0])) {
                    if (read.kind == AtlasTexel::Footprint) ++bake.uncolouredTexels, bake.uncolouredArea += read.area;
                    continue;
                }
                std::copy(value, value + channels, bake.maps[read.map].data() + texel * channels);
            }
        doneTexels += texels;
        if (options.progress) options.progress(doneTexels, totalTexels);
        first = last;
    }
    return bake;
}

}  // namespace octex
