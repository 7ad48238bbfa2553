// Surface rasterization into the cells of one depth (see rasterize.h).
#include "octex/rasterize.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <string>

#include "octex/mip.h"
#include "octex/tree_edit.h"
#include "octex/triangle_box.h"
#include "octex/triangle_cells.h"
#include "octex/vec3.h"

namespace octex {
namespace {

// The colour of one triangle in one cell (its normal flags are the triangle's: triangleFlags()).
struct Record {
    uint64_t key;  // the cell: cellKey()
    uint32_t triangle;
    uint32_t more;     // with more textures (RasterInput::moreLayouts): where their colours start, / 4·more textures
    double area;       // of the triangle's part inside the cell
    double colour[4];  // texture 0: ∫ colour dA over the part (area > 0), or the colour at the touching part

    bool operator<(const Record& o) const { return key != o.key ? key < o.key : triangle < o.triangle; }
};

// Per-thread scratch space.
struct Scratch {
    std::vector<Record> records;
    std::vector<double> moreColours;   // 4 per record per texture past the first, in record order
    std::vector<double> centroidSums;  // with centroids: 3 per record, ∫ position dA over the part, in record order
    std::vector<SurfaceSample> samples;
    std::vector<float> colours;
};

int triangleDepth(const RasterInput& in, uint32_t t) {
    return in.triangleDepths.empty() ? in.depth : int(in.triangleDepths[t]);
}

// The cells that must be nodes: every cell shallower than a triangle's depth
// that the triangle overlaps (triangleBoxOverlap: at least every cell it has
// a part in), down to the shallowest triangle depth (no triangle starts above
// it). Sorted cellKey()s. A triangle reaching such a cell from a shallower
// depth is rasterized into its children, so no leaf lies inside another.
// Empty when every triangle has one depth.
std::vector<uint64_t> nodeCells(const RasterInput& in, const std::vector<uint32_t>& valid) {
    if (in.triangleDepths.empty() || valid.empty()) return {};
    int shallowest = kMaxDepth;
    for (uint32_t t : valid) shallowest = std::min(shallowest, triangleDepth(in, t));
    tbb::enumerable_thread_specific<std::vector<uint64_t>> found;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, valid.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<uint64_t>& keys = found.local();
        for (size_t v = r.begin(); v != r.end(); ++v) {
            const uint32_t t = valid[v];
            const int depth = triangleDepth(in, t) - 1;
            if (depth < shallowest) continue;
            const RasterTriangle tri = inCellUnits(in.root, in.triangles[t], depth);
            const std::optional<CellRange> range = candidateCells(tri, depth);
            if (!range) continue;
            for (int64_t k = range->lo[2]; k <= range->hi[2]; ++k)
                for (int64_t j = range->lo[1]; j <= range->hi[1]; ++j)
                    for (int64_t i = range->lo[0]; i <= range->hi[0]; ++i) {
                        const Vec3d bmin{double(i), double(j), double(k)};
                        const Vec3d bmax{double(i + 1), double(j + 1), double(k + 1)};
                        if (!triangleBoxOverlap(tri[0], tri[1], tri[2], bmin, bmax)) continue;
                        // A parent's key is its child's shifted by one level (cellKey's marker bit moves with it).
                        uint64_t key = cellKey(CellCoord{depth, uint32_t(i), uint32_t(j), uint32_t(k)});
                        for (int d = depth; d >= shallowest; --d, key >>= 3) keys.push_back(key);
                    }
        }
    });
    std::vector<uint64_t> keys;
    for (const std::vector<uint64_t>& k : found) keys.insert(keys.end(), k.begin(), k.end());
    tbb::parallel_sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    return keys;
}

class TriangleRasterizer {
public:
    // `nodeCells`: sorted cellKey()s of the cells that are nodes (nodeCells() below).
    TriangleRasterizer(const RasterInput& in, const RasterOptions& opt, const std::vector<uint64_t>& nodeCells,
                       bool centroids)
        : m_in(in), m_opt(opt), m_nodeCells(nodeCells), m_centroids(centroids) {}

    // Works in cell units (inCellUnits), so that which cell holds a part of
    // the surface agrees with Octree::locate bit for bit. A cell at the
    // triangle's depth that is a node is split into its children, down to
    // cells that are not.
    void run(uint32_t t, Scratch& s) const {
        const int depth = triangleDepth(m_in, t);
        const RasterTriangle tri = inCellUnits(m_in.root, m_in.triangles[t], depth);
        const std::optional<CellRange> range = candidateCells(tri, depth);
        if (!range) return;
        forEachCellPart(tri, depth, *range,
                        [&](const CellCoord& cell, const ClippedPolygon& part) { visit(t, cell, part, s); });
    }

private:
    // The triangle's `part` in one cell: a record, or, where the cell is a
    // node, the same for each of its children that holds part of it.
    void visit(uint32_t t, const CellCoord& cell, const ClippedPolygon& part, Scratch& s) const {
        const uint64_t key = cellKey(cell);
        if (std::binary_search(m_nodeCells.begin(), m_nodeCells.end(), key)) {
            const RasterTriangle finer = inCellUnits(m_in.root, m_in.triangles[t], cell.depth + 1);
            for (int c = 0; c < 8; ++c) {
                ClippedPolygon childPart;
                if (cellHoldsPart(finer, cell.child(c), &childPart)) visit(t, cell.child(c), childPart, s);
            }
            return;
        }
        Record r{};
        r.key = key;
        r.triangle = t;
        const size_t more = m_in.moreLayouts.size();
        r.more = uint32_t(s.records.size());
        s.moreColours.resize(4 * more * (s.records.size() + 1), 0.0);
        if (m_centroids) s.centroidSums.resize(3 * (s.records.size() + 1), 0.0);
        if (integrate(t, part, r, s)) {
            s.records.push_back(r);
        } else {
            s.moreColours.resize(4 * more * s.records.size());
            if (m_centroids) s.centroidSums.resize(3 * s.records.size());
        }
    }

    SurfaceSample sampleAt(uint32_t t, const std::array<double, 3>& bary) const {
        const RasterTriangle& tri = m_in.triangles[t];
        SurfaceSample p;
        p.triangle = t;
        p.bary = bary;
        for (int a = 0; a < 3; ++a) p.position[a] = bary[0] * tri[0][a] + bary[1] * tri[1][a] + bary[2] * tri[2][a];
        if (!m_in.cornerUvs.empty()) {
            const auto& uv = m_in.cornerUvs[t];
            for (int a = 0; a < 2; ++a) p.uv[a] = bary[0] * uv[0][a] + bary[1] * uv[1][a] + bary[2] * uv[2][a];
        }
        return p;
    }

    std::array<double, 2> uvAt(uint32_t t, const std::array<double, 3>& b) const {
        const auto& uv = m_in.cornerUvs[t];
        return {b[0] * uv[0][0] + b[1] * uv[1][0] + b[2] * uv[2][0],
                b[0] * uv[0][1] + b[1] * uv[1][1] + b[2] * uv[2][1]};
    }

    int samplesPerEdge(uint32_t t, const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2) const {
        int n = m_opt.samplesPerEdge;
        if (m_opt.uvSpacing > 0.0 && !m_in.cornerUvs.empty()) {
            const std::array<double, 2> uv[3] = {uvAt(t, v0.bary), uvAt(t, v1.bary), uvAt(t, v2.bary)};
            double longest = 0.0;
            for (int e = 0; e < 3; ++e) {
                const auto& p = uv[e];
                const auto& q = uv[(e + 1) % 3];
                longest = std::max(longest, std::hypot(q[0] - p[0], q[1] - p[1]));
            }
            const double want = std::ceil(longest / m_opt.uvSpacing);
            if (want > double(n)) n = want >= double(m_opt.maxSamplesPerEdge) ? m_opt.maxSamplesPerEdge : int(want);
        }
        return std::min(n, m_opt.maxSamplesPerEdge);
    }

    // Integrates the colour over the part; false when rounding left no sub-triangle with area.
    bool integrate(uint32_t t, const ClippedPolygon& poly, Record& r, Scratch& s) const {
        {
            const ClipVertex& v0 = poly.vertices[0];
            for (size_t f = 1; f + 1 < poly.count; ++f) {
                const ClipVertex& v1 = poly.vertices[f];
                const ClipVertex& v2 = poly.vertices[f + 1];
                const double area = triangleArea(v0.position, v1.position, v2.position);
                if (!(area > 0.0)) continue;
                if (m_centroids) {  // the centroid rule, exact for a position
                    std::array<double, 3> b;
                    for (int a = 0; a < 3; ++a) b[a] = (v0.bary[a] + v1.bary[a] + v2.bary[a]) / 3.0;
                    const std::array<double, 3> p = sampleAt(t, b).position;
                    for (int a = 0; a < 3; ++a) s.centroidSums[3 * size_t(r.more) + size_t(a)] += area * p[a];
                }
                const int n = samplesPerEdge(t, v0, v1, v2);
                // Centroids of the n × n sub-triangles, in the fan triangle's (s, t) parameters.
                s.samples.clear();
                const double inv = 1.0 / double(n);
                auto add = [&](double ps, double pt) {
                    std::array<double, 3> b;
                    for (int a = 0; a < 3; ++a)
                        b[a] = v0.bary[a] + ps * (v1.bary[a] - v0.bary[a]) + pt * (v2.bary[a] - v0.bary[a]);
                    s.samples.push_back(sampleAt(t, b));
                };
                for (int i = 0; i < n; ++i)
                    for (int j = 0; i + j < n; ++j) {
                        add((i + 1.0 / 3.0) * inv, (j + 1.0 / 3.0) * inv);
                        if (i + j <= n - 2) add((i + 2.0 / 3.0) * inv, (j + 2.0 / 3.0) * inv);
                    }
                const size_t textures = 1 + m_in.moreLayouts.size();
                s.colours.assign(4 * textures * s.samples.size(), 0.0f);
                m_in.color->sample(s.samples.data(), s.samples.size(), s.colours.data());
                const double w = area / double(s.samples.size());
                for (size_t x = 0; x < textures; ++x) {
                    double sum[4] = {0.0, 0.0, 0.0, 0.0};
                    for (size_t q = 0; q < s.samples.size(); ++q)
                        for (int c = 0; c < 4; ++c) sum[c] += double(s.colours[4 * (textures * q + x) + size_t(c)]);
                    double* into = x == 0 ? r.colour : &s.moreColours[4 * ((textures - 1) * r.more + x - 1)];
                    for (int c = 0; c < 4; ++c) into[c] += w * sum[c];
                }
                r.area += area;
            }
        }
        return r.area > 0.0;
    }

    const RasterInput& m_in;
    const RasterOptions& m_opt;
    const std::vector<uint64_t>& m_nodeCells;
    bool m_centroids;
};

Status validate(const RasterInput& in, const RasterOptions& opt) {
    OCTEX_RETURN_IF_ERROR(in.layout.validate());
    for (const ChannelLayout& layout : in.moreLayouts) OCTEX_RETURN_IF_ERROR(layout.validate());
    if (!isValidRootCube(in.root)) return invalidArgument("rasterize: invalid root cube");
    if (in.depth < 1 || in.depth > kMaxDepth)
        return invalidArgument("rasterize: depth " + std::to_string(in.depth) + " outside 1.." +
                               std::to_string(kMaxDepth));
    if (in.color == nullptr) return invalidArgument("rasterize: no colour source");
    if (!in.triangleDepths.empty() && in.triangleDepths.size() != in.triangles.size())
        return invalidArgument("rasterize: " + std::to_string(in.triangleDepths.size()) + " triangle depths for " +
                               std::to_string(in.triangles.size()) + " triangles");
    for (uint8_t d : in.triangleDepths)
        if (d < 1 || d > in.depth)
            return invalidArgument("rasterize: triangle depth " + std::to_string(d) + " outside 1.." +
                                   std::to_string(in.depth));
    if (!in.cornerUvs.empty() && in.cornerUvs.size() != in.triangles.size())
        return invalidArgument("rasterize: " + std::to_string(in.cornerUvs.size()) + " corner UV sets for " +
                               std::to_string(in.triangles.size()) + " triangles");
    if (in.triangles.size() > size_t(UINT32_MAX)) return invalidArgument("rasterize: too many triangles");
    if (opt.samplesPerEdge < 1) return invalidArgument("rasterize: samplesPerEdge must be >= 1");
    if (opt.maxSamplesPerEdge < opt.samplesPerEdge)
        return invalidArgument("rasterize: maxSamplesPerEdge must be >= samplesPerEdge");
    if (!(opt.uvSpacing >= 0.0) || !std::isfinite(opt.uvSpacing))
        return invalidArgument("rasterize: uvSpacing must be finite and >= 0");
    if (!in.surfaces.empty() && in.surfaces.size() != in.triangles.size())
        return invalidArgument("rasterize: " + std::to_string(in.surfaces.size()) + " surface numbers for " +
                               std::to_string(in.triangles.size()) + " triangles");
    if (!(opt.conflictTolerance >= 0.0)) return invalidArgument("rasterize: conflictTolerance must be >= 0");
    return Status::ok();
}

// The surfaces of one cell: their area and colour there.
struct CellSurface {
    uint32_t surface;
    double area;
    double colour[4];  // ∫ colour dA
};

// Whether a cell must show two colours (RasterReport::conflictArea): its
// flags face both ways on an axis, or two of its surfaces differ in colour.
bool cellConflicts(const std::vector<CellSurface>& surfaces, uint8_t flags, const ChannelLayout& layout,
                   double tolerance) {
    if (hasOpposingNormals(flags)) return true;
    const auto stored = [&](const CellSurface& s, int c) {
        const double v = s.colour[c] / s.area;
        return layout.isSrgbChannel(c) ? double(linearToSrgb(float(std::clamp(v, 0.0, 1.0)))) : v;
    };
    for (size_t a = 0; a < surfaces.size(); ++a)
        for (size_t b = a + 1; b < surfaces.size(); ++b)
            for (int c = 0; c < layout.channels; ++c)
                if (std::abs(stored(surfaces[a], c) - stored(surfaces[b], c)) > tolerance + 1e-6) return true;
    return false;
}

// p, or the point nearest it toward the cell's centre that cellAt finds in
// the cell: rounding can leave a centroid just outside its cell (a triangle
// in a cell's boundary plane belongs to the cell above the plane).
std::array<double, 3> insideCell(const RootCube& root, const CellCoord& cell, const std::array<double, 3>& p) {
    const std::array<double, 3> centre = root.cellCenter(cell);
    std::array<double, 3> q = p;
    for (double t = 1e-12; t < 1.0; t *= 16.0) {
        const std::optional<CellCoord> at = root.cellAt(q, cell.depth);
        if (at && *at == cell) return q;
        for (size_t a = 0; a < 3; ++a) q[a] = p[a] + t * (centre[a] - p[a]);
    }
    return centre;
}

}  // namespace

Result<std::vector<Octree>> rasterizeSurfaces(const RasterInput& input, const RasterOptions& options,
                                              RasterReport* report, std::vector<std::array<double, 3>>* centroids) {
    OCTEX_RETURN_IF_ERROR(validate(input, options));
    RasterReport rep;
    rep.triangles = input.triangles.size();

    // Triangles to rasterize: finite and of nonzero area.
    std::vector<uint32_t> valid;
    valid.reserve(input.triangles.size());
    for (size_t t = 0; t < input.triangles.size(); ++t) {
        const RasterTriangle& tri = input.triangles[t];
        bool finite = isFinite(tri[0]) && isFinite(tri[1]) && isFinite(tri[2]);
        if (finite && !input.cornerUvs.empty())
            for (const auto& uv : input.cornerUvs[t]) finite = finite && std::isfinite(uv[0]) && std::isfinite(uv[1]);
        if (!finite) {
            ++rep.skippedNonFinite;
            continue;
        }
        if (!hasArea(tri)) {
            ++rep.skippedDegenerate;
            continue;
        }
        valid.push_back(uint32_t(t));
    }

    // Records, in parallel; their order across threads does not matter (sorted below).
    const std::vector<uint64_t> nodes = nodeCells(input, valid);
    const TriangleRasterizer rasterizer(input, options, nodes, centroids != nullptr);
    tbb::enumerable_thread_specific<Scratch> scratch;
    std::atomic<uint64_t> done{0};
    // The records' bytes, counted twice: the per-thread ones and their concatenation below.
    const size_t more = input.moreLayouts.size();
    const size_t recordBytes = 2 * (sizeof(Record) + sizeof(double) * (4 * more + (centroids ? 3 : 0)));
    std::atomic<uint64_t> recordCount{0};
    std::atomic<bool> overLimit{false};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, valid.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        if (overLimit.load(std::memory_order_relaxed)) return;
        Scratch& s = scratch.local();
        const size_t before = s.records.size();
        for (size_t v = r.begin(); v != r.end(); ++v) rasterizer.run(valid[v], s);
        if ((recordCount += s.records.size() - before) * recordBytes > options.limits.maxMemoryBytes) {
            overLimit = true;
            std::vector<Record>().swap(s.records);  // what is made is dropped at once
            return;
        }
        const uint64_t now = done += r.size();
        if (options.progress) options.progress(now, valid.size());
    });
    if (overLimit)
        return limitExceeded("rasterize: the surface's (cell, triangle) pairs take more than " +
                             std::to_string(options.limits.maxMemoryBytes >> 20) + " MiB (the memory limit) at depth " +
                             std::to_string(input.depth) + ": a smaller depth, or a larger limit");
    std::vector<Record> records;
    std::vector<double> moreColours, centroidSums;
    {
        size_t total = 0;
        for (const Scratch& s : scratch) total += s.records.size();
        if (more > 0 && total > size_t(UINT32_MAX))
            return limitExceeded("rasterize: " + std::to_string(total) + " (cell, triangle) pairs for " +
                                 std::to_string(more + 1) + " textures");
        records.reserve(total);
        moreColours.reserve(4 * more * total);
        if (centroids) centroidSums.reserve(3 * total);
        for (Scratch& s : scratch) {
            const uint32_t offset = uint32_t(records.size());
            for (Record r : s.records) {
                r.more += offset;
                records.push_back(r);
            }
            moreColours.insert(moreColours.end(), s.moreColours.begin(), s.moreColours.end());
            centroidSums.insert(centroidSums.end(), s.centroidSums.begin(), s.centroidSums.end());
            std::vector<Record>().swap(s.records);
            std::vector<double>().swap(s.moreColours);
            std::vector<double>().swap(s.centroidSums);
        }
    }
    // (cell, triangle) pairs are unique, so this order is total and the reduction below fixed.
    tbb::parallel_sort(records.begin(), records.end());
    rep.pairs = records.size();

    std::vector<uint8_t> flagsOf(input.triangles.size(), 0);
    for (uint32_t t : valid) {
        const RasterTriangle& tri = input.triangles[t];
        flagsOf[t] = normalFlagFor(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])));
    }
    std::vector<std::vector<LeafSample>> leaves(1 + more);
    uint32_t surfaceCount = 0;
    for (uint32_t surface : input.surfaces) surfaceCount = std::max(surfaceCount, surface + 1);
    rep.surfaceArea.assign(surfaceCount, 0.0);
    rep.conflictArea.assign(surfaceCount, 0.0);
    std::vector<CellSurface> cellSurfaces;
    // With centroids: each cell of leaves[0] and its centroid, in that order.
    std::vector<CellCoord> cells;
    std::vector<std::array<double, 3>> cellCentroids;
    for (size_t b = 0; b < records.size();) {
        size_t e = b;
        double area = 0.0;
        double sum[4] = {0.0, 0.0, 0.0, 0.0};
        double touch[4] = {0.0, 0.0, 0.0, 0.0};
        uint8_t flags = 0;
        for (; e < records.size() && records[e].key == records[b].key; ++e) {
            const Record& r = records[e];
            flags |= flagsOf[r.triangle];
            for (int c = 0; c < 4; ++c) (r.area > 0.0 ? sum : touch)[c] += r.colour[c];
            area += r.area;
        }
        if (surfaceCount > 0) {
            // Areas are in cell units of the record's depth: the report's are in cells of input.depth.
            const double toReport = std::ldexp(1.0, 2 * (input.depth - cellFromKey(records[b].key).depth));
            cellSurfaces.clear();
            for (size_t r = b; r < e; ++r) {
                const Record& rec = records[r];
                if (!(rec.area > 0.0)) continue;
                const uint32_t surface = input.surfaces[rec.triangle];
                rep.surfaceArea[surface] += rec.area * toReport;
                auto it = std::find_if(cellSurfaces.begin(), cellSurfaces.end(),
                                       [&](const CellSurface& cs) { return cs.surface == surface; });
                if (it == cellSurfaces.end())
                    it = cellSurfaces.insert(cellSurfaces.end(), {surface, 0.0, {0, 0, 0, 0}});
                it->area += rec.area;
                for (int c = 0; c < 4; ++c) it->colour[c] += rec.colour[c];
            }
            if (cellConflicts(cellSurfaces, flags, input.layout, options.conflictTolerance))
                for (const CellSurface& cs : cellSurfaces) rep.conflictArea[cs.surface] += cs.area * toReport;
        }
        LeafSample leaf;
        leaf.cell = cellFromKey(records[b].key);
        leaf.normalFlags = flags;
        if (centroids) {
            std::array<double, 3> moment{};
            for (size_t r = b; r < e; ++r)
                for (int a = 0; a < 3; ++a) moment[size_t(a)] += centroidSums[3 * size_t(records[r].more) + size_t(a)];
            std::array<double, 3> centroid = input.root.cellCenter(leaf.cell);
            if (area > 0.0)
                for (int a = 0; a < 3; ++a) centroid[size_t(a)] = moment[size_t(a)] / area;
            cells.push_back(leaf.cell);
            cellCentroids.push_back(insideCell(input.root, leaf.cell, centroid));
        }
        for (size_t x = 0; x <= more; ++x) {
            double moreSum[4] = {0.0, 0.0, 0.0, 0.0}, moreTouch[4] = {0.0, 0.0, 0.0, 0.0};
            if (x > 0)
                for (size_t r = b; r < e; ++r) {
                    const double* colour = &moreColours[4 * (more * records[r].more + x - 1)];
                    for (int c = 0; c < 4; ++c) (records[r].area > 0.0 ? moreSum : moreTouch)[c] += colour[c];
                }
            const double* s = x == 0 ? sum : moreSum;
            const double* t = x == 0 ? touch : moreTouch;
            float value[4];
            for (int c = 0; c < 4; ++c) value[c] = float(area > 0.0 ? s[c] / area : t[c] / double(e - b));
            encodeValue(x == 0 ? input.layout : input.moreLayouts[x - 1], value, leaf.value.data());
            leaves[x].push_back(leaf);
        }
        b = e;
    }
    rep.cells = leaves[0].size();
    std::vector<Record>().swap(records);
    std::vector<double>().swap(moreColours);
    std::vector<double>().swap(centroidSums);

    std::vector<Octree> trees;
    for (size_t x = 0; x <= more; ++x) {
        OCTEX_ASSIGN_OR_RETURN(Octree tree, buildOctree(x == 0 ? input.layout : input.moreLayouts[x - 1], input.root,
                                                        input.depth, std::move(leaves[x]), options.limits));
        if (!nodes.empty()) holdValuesBesideLeaves(tree);
        trees.push_back(std::move(tree));
    }
    if (centroids) {  // into the trees' leaf order
        const Octree& tree = trees[0];
        centroids->assign(tree.leafCount(), {0.0, 0.0, 0.0});
        tbb::parallel_for(tbb::blocked_range<size_t>(0, cells.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const Octree::Location at = tree.locate(cells[i]);
                if (at.kind == Octree::Location::Kind::Leaf)
                    (*centroids)[tree.leafIndex(at.node, at.child)] = cellCentroids[i];
            }
        });
    }
    if (report != nullptr) *report = rep;
    return trees;
}

Result<Octree> rasterizeSurface(const RasterInput& input, const RasterOptions& options, RasterReport* report) {
    if (!input.moreLayouts.empty()) return invalidArgument("rasterize: several layouts need rasterizeSurfaces");
    OCTEX_ASSIGN_OR_RETURN(std::vector<Octree> trees, rasterizeSurfaces(input, options, report));
    return std::move(trees[0]);
}

}  // namespace octex
