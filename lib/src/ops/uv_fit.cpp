// fitUvMaps: surface samples, their Smooth stencils, the normal equations row by row, conjugate gradients per channel.
#include "octex/uv_fit.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "bake_triangles.h"
#include "octex/lookup.h"
#include "octex/tree_edit.h"
#include "octex/vec3.h"

namespace octex {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
constexpr size_t kRowsPerChunk = 1024;
constexpr size_t kSamplesPerChunk = 16384;

// One surface sample: its own cell's leaf (kNone: dropped), which of that
// leaf's 27 stencil cells are leaves, and their normalised weights.
struct Sample {
    uint32_t leaf;
    uint32_t present;  // bit n: stencil cell n is a leaf
    float alpha;       // area in cell² units
    float colour[4];   // linear RGBA
    float weight[4];   // the residual's weight (residualWeight())
    float phi[27];     // weights of the present cells, summing to 1; 0 elsewhere
};

// The leaves, numbered in Morton order, and the 27 cells around each.
class LeafIndex {
public:
    LeafIndex(const std::vector<LeafSample>& leaves, int depth) : m_cells(int64_t(1) << depth) {
        std::vector<std::pair<uint64_t, uint32_t>> order(leaves.size());
        for (size_t l = 0; l < leaves.size(); ++l)
            order[l] = {mortonEncode(leaves[l].cell.i, leaves[l].cell.j, leaves[l].cell.k), uint32_t(l)};
        std::sort(order.begin(), order.end());
        m_morton.resize(order.size());
        m_collected.resize(order.size());
        for (size_t u = 0; u < order.size(); ++u) {
            m_morton[u] = order[u].first;
            m_collected[u] = order[u].second;
        }
        m_neighbours.resize(27 * order.size());
        tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t u = r.begin(); u != r.end(); ++u) {
                uint32_t i, j, k;
                mortonDecode(m_morton[u], i, j, k);
                for (int n = 0; n < 27; ++n)
                    m_neighbours[27 * u + size_t(n)] =
                        find({int64_t(i) + n % 3 - 1, int64_t(j) + n / 3 % 3 - 1, int64_t(k) + n / 9 - 1});
            }
        });
    }

    size_t size() const { return m_morton.size(); }
    // The leaf of cell c, or kNone.
    uint32_t find(const std::array<int64_t, 3>& c) const {
        for (int64_t v : c)
            if (v < 0 || v >= m_cells) return kNone;
        const uint64_t code = mortonEncode(uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2]));
        const auto it = std::lower_bound(m_morton.begin(), m_morton.end(), code);
        return it != m_morton.end() && *it == code ? uint32_t(it - m_morton.begin()) : kNone;
    }
    // Stencil cell n (x fastest, offsets −1..1) around leaf u: a leaf or kNone.
    uint32_t neighbour(uint32_t u, int n) const { return m_neighbours[27 * size_t(u) + size_t(n)]; }
    // Where leaf u is in collectLeaves() order.
    uint32_t collected(uint32_t u) const { return m_collected[u]; }

private:
    int64_t m_cells;
    std::vector<uint64_t> m_morton;
    std::vector<uint32_t> m_collected;
    std::vector<uint32_t> m_neighbours;
};

Status checkInput(const Octree& tree, const BakeInput& input) {
    if (tree.layout() != input.layout || tree.maxDepth() < input.depth || tree.root() != input.root)
        return invalidArgument("fit: the tree is not the bake of this input (layout, root cube or depth differ)");
    return Status::ok();
}

// Whether the tree is one-depth at the input's depth without held values (a
// one-depth bake straight from bakeUvMaps): the 27-leaf path.
bool isOneDepthBake(const Octree& tree, const BakeInput& input) {
    if (tree.maxDepth() != input.depth) return false;
    const OctreeStats stats = tree.stats();
    for (int d = 0; d < tree.maxDepth(); ++d)
        if (stats.leavesPerDepth[size_t(d)] > 0) return false;
    for (Octree::NodeIndex n = 0; n < Octree::NodeIndex(tree.nodeCount()); ++n)
        if (tree.hasHeldValue(n)) return false;
    return true;
}

// The samples of one triangle: n × n centroids of congruent sub-triangles (as
// the rasterizer integrates), written from `first` on.
constexpr int kMaxSubsamplesPerEdge = 8;

struct LatticeScratch {
    std::vector<SurfaceSample> centres, points;
    std::vector<float> pointColours, colours;
};

// A surface point of triangle t at (s, t) parameters (ps, pt): barycentrics (1 - ps - pt, ps, pt).
SurfaceSample surfacePoint(const RasterTriangle& tri, uint32_t t, double ps, double pt) {
    SurfaceSample s;
    s.triangle = t;
    s.bary = {1.0 - ps - pt, ps, pt};
    for (int a = 0; a < 3; ++a)
        s.position[size_t(a)] =
            s.bary[0] * tri[0][size_t(a)] + s.bary[1] * tri[1][size_t(a)] + s.bary[2] * tri[2][size_t(a)];
    return s;
}

// Row i of triangle t's sample lattice (n per edge: the centroids of its n × n
// sub-triangles, 2(n − i) − 1 in the row) into scratch.centres, and into scratch.colours
// (4 per sample) each one's colour: the mean of the map over its own
// sub-triangle, at the centroids of that sub-triangle split k × k, k enough
// that they lie at most a texel of the finest map apart in UV, at most
// kMaxSubsamplesPerEdge. So where the map
// is finer than the lattice (a tiled map under the size budget) a sample is
// what the map looks like at the lattice's spacing, as a cell average is,
// not a point that aliases its detail; where a texel spans the sub-triangle,
// k = 1 and the colour is the map at the centroid.
void latticeRow(const detail::BakeTriangles& tris, const detail::MaterialColorSource& colour, uint32_t t, int n, int i,
                LatticeScratch& scratch) {
    std::vector<SurfaceSample>& centres = scratch.centres;
    std::vector<SurfaceSample>& points = scratch.points;
    std::vector<float>& pointColours = scratch.pointColours;
    std::vector<float>& colours = scratch.colours;
    const RasterTriangle& tri = tris.triangles[t];
    int k = 1;
    if (tris.finestMap > 0) {
        const double want = std::ceil(detail::longestUvEdge(tris.cornerUvs[t]) / double(n) * tris.finestMap);
        k = int(std::clamp(want, 1.0, double(kMaxSubsamplesPerEdge)));
    }
    const double inv = 1.0 / (double(n) * double(k));
    centres.clear();
    points.clear();
    // Sub-triangle (a0, b0) + (1, 0), (0, 1) up, or (a0, b0) − (1, 0), (0, 1) down, in lattice units.
    auto add = [&](double a0, double b0, double sign) {
        centres.push_back(surfacePoint(tri, t, (a0 + sign / 3.0) / double(n), (b0 + sign / 3.0) / double(n)));
        for (int a = 0; a < k; ++a)
            for (int b = 0; a + b < k; ++b) {
                const double ua = double(a) + 1.0 / 3.0, ub = double(b) + 1.0 / 3.0;
                points.push_back(surfacePoint(tri, t, (a0 * k + sign * ua) * inv, (b0 * k + sign * ub) * inv));
                if (a + b <= k - 2)
                    points.push_back(surfacePoint(tri, t, (a0 * k + sign * (ua + 1.0 / 3.0)) * inv,
                                                  (b0 * k + sign * (ub + 1.0 / 3.0)) * inv));
            }
    };
    for (int j = 0; i + j < n; ++j) {
        add(double(i), double(j), 1.0);
        if (i + j <= n - 2) add(double(i + 1), double(j + 1), -1.0);
    }
    pointColours.assign(4 * points.size(), 0.0f);
    colour.sample(points.data(), points.size(), pointColours.data());
    const size_t group = size_t(k) * size_t(k);
    colours.assign(4 * centres.size(), 0.0f);
    for (size_t q = 0; q < centres.size(); ++q) {
        double sum[4] = {0, 0, 0, 0};
        for (size_t p = q * group; p < (q + 1) * group; ++p)
            for (int c = 0; c < 4; ++c) sum[c] += double(pointColours[4 * p + size_t(c)]);
        for (int c = 0; c < 4; ++c) colours[4 * q + size_t(c)] = float(sum[c] / double(group));
    }
}

class SampleMaker {
public:
    SampleMaker(const detail::BakeTriangles& tris, const BakeInput& input, const LeafIndex& leaves,
                const detail::MaterialColorSource& colour)
        : m_tris(tris), m_input(input), m_leaves(leaves), m_colour(colour) {}

    // Row i of triangle t's lattice (n per edge): 2(n − i) − 1 samples.
    void row(uint32_t t, int n, int i, double alpha, Sample* out, LatticeScratch& scratch) const {
        latticeRow(m_tris, m_colour, t, n, i, scratch);
        const std::vector<SurfaceSample>& centres = scratch.centres;
        const std::vector<float>& colours = scratch.colours;
        for (size_t q = 0; q < centres.size(); ++q) {
            Sample& s = out[q];
            s = Sample{};
            s.leaf = kNone;
            s.alpha = float(alpha);
            for (int c = 0; c < 4; ++c) s.colour[c] = colours[4 * q + size_t(c)];
            SmoothStencil stencil;
            if (!smoothStencilAt(m_input.root, m_input.depth, centres[q].position, stencil)) continue;
            const uint32_t leaf = m_leaves.find(stencil.centre);
            if (leaf == kNone) continue;
            s.leaf = leaf;
            double sum = 0.0;
            for (int c = 0; c < 27; ++c)
                if (m_leaves.neighbour(leaf, c) != kNone) {
                    s.present |= 1u << c;
                    sum += double(stencil.weights[size_t(c)]);
                }
            for (int c = 0; c < 27; ++c)
                if (s.present >> c & 1u) s.phi[c] = float(double(stencil.weights[size_t(c)]) / sum);
        }
    }

private:
    const detail::BakeTriangles& m_tris;
    const BakeInput& m_input;
    const LeafIndex& m_leaves;
    const detail::MaterialColorSource& m_colour;
};

// The sRGB curve's slope at linear x (clamped to [0, 1]).
double srgbSlope(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 : 1.055 / 2.4 * std::pow(x, 1.0 / 2.4 - 1.0);
}

// The weight of the residual of channel c at a sample where the look-up of
// the last step's values is v0: 1 in linear light (alpha, linear layouts,
// encodedError off), else the square of the sRGB curve's slope at v0 (uv_fit.h).
double residualWeight(const ChannelLayout& layout, bool encoded, int c, double v0) {
    if (!encoded || !layout.isSrgbChannel(c)) return 1.0;
    const double slope = srgbSlope(v0);
    return slope * slope;
}

// Each sample's residual weights (residualWeight) at the look-up there of
// the last solve's values, `lookUp(sample, channel)`.
template <typename SampleType, typename LookUp>
void weighAtLookUp(std::vector<SampleType>& samples, const ChannelLayout& layout, bool encoded, LookUp&& lookUp) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, samples.size(), kSamplesPerChunk),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t q = r.begin(); q != r.end(); ++q)
                              for (int c = 0; c < layout.channels; ++c)
                                  samples[q].weight[c] =
                                      float(residualWeight(layout, encoded, c, lookUp(samples[q], c)));
                      });
}

// The error of look-up v against colour g on channel c (uv_fit.h's e).
double residual(const ChannelLayout& layout, bool encoded, int c, double v, float g) {
    if (!encoded || !layout.isSrgbChannel(c)) return v - double(g);
    return double(linearToSrgb(float(std::clamp(v, 0.0, 1.0)))) - double(linearToSrgb(std::clamp(g, 0.0f, 1.0f)));
}

// Σ error / Σ weight of what add(q, error, weight) adds for samples q in
// [0, count), summed in fixed chunks of samples (the same sum whatever the threads).
template <typename AddSample>
double chunkedMeanError(size_t count, AddSample&& add) {
    const size_t chunks = (count + kSamplesPerChunk - 1) / kSamplesPerChunk;
    std::vector<double> error(chunks, 0.0), weight(chunks, 0.0);
    tbb::parallel_for(size_t(0), chunks, [&](size_t chunk) {
        const size_t end = std::min(count, (chunk + 1) * kSamplesPerChunk);
        for (size_t q = chunk * kSamplesPerChunk; q < end; ++q) add(q, error[chunk], weight[chunk]);
    });
    double e = 0.0, w = 0.0;
    for (size_t chunk = 0; chunk < chunks; ++chunk) {
        e += error[chunk];
        w += weight[chunk];
    }
    return w > 0.0 ? e / w : 0.0;
}

// Σ α e(Σ φ v, g)² / Σ α over the channels (e: residual()), for values v (leaf-major, `channels` each).
double dataError(const std::vector<Sample>& samples, const std::vector<double>& values, const ChannelLayout& layout,
                 bool encoded, const LeafIndex& leaves) {
    const int channels = layout.channels;
    return chunkedMeanError(samples.size(), [&](size_t q, double& error, double& weight) {
        const Sample& s = samples[q];
        if (s.leaf == kNone) return;
        for (int c = 0; c < channels; ++c) {
            double v = 0.0;
            for (int n = 0; n < 27; ++n)
                if (s.present >> n & 1u)
                    v += double(s.phi[n]) * values[size_t(channels) * leaves.neighbour(s.leaf, n) + size_t(c)];
            const double e = residual(layout, encoded, c, v, s.colour[c]);
            error += double(s.alpha) * e * e;
        }
        weight += double(s.alpha);
    });
}

// One chunk of rows of the normal matrices (one per weighting, see
// residualWeight()), in CSR pieces: the same columns, values per matrix.
struct RowChunk {
    std::vector<int> columns;
    std::vector<double> values[4];
    std::vector<int> rowEntries;
};

// The normal matrices from their row chunks (freed as they are copied), and
// one conjugate-gradient solve per channel started from the averages.
Status solveNormalEquations(std::vector<RowChunk>& chunks, size_t count, int matrices, int channels,
                            const std::vector<double>& rhs, const std::vector<double>& average,
                            const FitOptions& options, std::vector<double>& fitted, std::vector<int>& iterations,
                            std::vector<double>& residual) {
    using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
    const Eigen::Index size = Eigen::Index(count);
    std::vector<Matrix> normal;
    {
        size_t nonZeros = 0;
        for (const RowChunk& c : chunks) nonZeros += c.columns.size();
        if (nonZeros >= size_t(INT_MAX))
            return limitExceeded("fit: the normal matrix has too many entries (" + std::to_string(nonZeros) + ")");
        for (int mat = 0; mat < matrices; ++mat) {
            Matrix& m = normal.emplace_back(size, size);
            m.resizeNonZeros(Eigen::Index(nonZeros));
            int* outer = m.outerIndexPtr();
            size_t at = 0, row = 0;
            outer[0] = 0;
            for (RowChunk& c : chunks) {
                std::copy(c.columns.begin(), c.columns.end(), m.innerIndexPtr() + at);
                std::copy(c.values[mat].begin(), c.values[mat].end(), m.valuePtr() + at);
                at += c.columns.size();
                for (int entries : c.rowEntries) {
                    outer[row + 1] = outer[row] + entries;
                    ++row;
                }
                std::vector<double>().swap(c.values[mat]);
            }
        }
        std::vector<RowChunk>().swap(chunks);
    }

    fitted.assign(average.size(), 0.0);
    iterations.assign(size_t(channels), 0);
    residual.assign(size_t(channels), 0.0);
    tbb::parallel_for(0, channels, [&](int ch) {
        Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper> cg;
        cg.setTolerance(options.tolerance);
        cg.setMaxIterations(options.maxIterations);
        cg.compute(normal[size_t(matrices > 1 ? ch : 0)]);
        Eigen::VectorXd b(size), guess(size);
        for (size_t u = 0; u < count; ++u) {
            b[Eigen::Index(u)] = rhs[size_t(channels) * u + size_t(ch)];
            guess[Eigen::Index(u)] = average[size_t(channels) * u + size_t(ch)];
        }
        const Eigen::VectorXd x = cg.solveWithGuess(b, guess);
        iterations[size_t(ch)] = int(cg.iterations());
        residual[size_t(ch)] = cg.error();
        for (size_t u = 0; u < count; ++u) fitted[size_t(channels) * u + size_t(ch)] = x[Eigen::Index(u)];
    });
    return Status::ok();
}

// x clamped to the sample type's range (storableRange, channels.h), or
// `average` where x is not finite.
double clampToSampleType(const ChannelLayout& layout, double x, double average) {
    double lo, hi;
    storableRange(layout.type, lo, hi);
    return std::isfinite(x) ? std::clamp(x, lo, hi) : average;
}

// Unknown u's fitted values clamped to the sample type (toward its average)
// into v: how many of them the clamping changed.
uint64_t clampFitted(const ChannelLayout& layout, const std::vector<double>& fitted, const std::vector<double>& average,
                     size_t u, float* v) {
    const int channels = layout.channels;
    uint64_t changed = 0;
    for (int c = 0; c < channels; ++c) {
        const double x = fitted[size_t(channels) * u + size_t(c)];
        const double y = clampToSampleType(layout, x, average[size_t(channels) * u + size_t(c)]);
        if (y != x) ++changed;
        v[c] = float(y);
    }
    return changed;
}

// ---------------------------------------------------------------------------------------------
// Mixed depths (local depths, held values): the unknowns are every leaf value
// and every held value, and each sample's stencil is the look-up's own
// (SmoothStoredStencil, lookup.h): a sparse combination of them.

// One surface sample of the mixed-depth fit: its terms [first, first + count)
// (count 0: dropped), area and colour.
struct MixedSample {
    uint64_t first;
    uint32_t count;
    float alpha;
    float colour[4];  // linear RGBA
    float weight[4];  // the residual's weight (residualWeight())
};

struct MixedTerm {
    uint32_t unknown;
    float phi;
};

constexpr size_t kTrianglesPerChunk = 64;

// Σ α e(Σ φ v, g)² / Σ α over the channels (e: residual()), for values v (unknown-major).
double mixedError(const std::vector<MixedSample>& samples, const std::vector<MixedTerm>& terms,
                  const std::vector<double>& values, const ChannelLayout& layout, bool encoded) {
    const int channels = layout.channels;
    return chunkedMeanError(samples.size(), [&](size_t q, double& error, double& weight) {
        const MixedSample& s = samples[q];
        if (s.count == 0) return;
        for (int c = 0; c < channels; ++c) {
            double v = 0.0;
            for (uint64_t t = s.first; t < s.first + s.count; ++t)
                v += double(terms[t].phi) * values[size_t(channels) * terms[t].unknown + size_t(c)];
            const double e = residual(layout, encoded, c, v, s.colour[c]);
            error += double(s.alpha) * e * e;
        }
        weight += double(s.alpha);
    });
}

// Per thread: a dense row of the normal matrices and which columns it touches.
struct RowScratch {
    std::vector<double> acc[4];
    std::vector<uint32_t> stamp;
    std::vector<uint32_t> touched;
};

Result<Octree> fitMixedDepths(const Octree& baked, const BakeInput& input, const FitOptions& options,
                              FitReport* report) {
    OCTEX_ASSIGN_OR_RETURN(const detail::BakeTriangles tris, detail::bakeTriangles(input));
    const ChannelLayout& layout = baked.layout();
    const int channels = layout.channels;

    // The unknowns: the leaves in the tree's leaf order, then the held values in node order.
    const size_t leafCount = baked.leafCount();
    std::vector<uint32_t> heldUnknown(baked.nodeCount(), kNone);
    std::vector<Octree::NodeIndex> heldNode;
    for (Octree::NodeIndex n = 0; n < Octree::NodeIndex(baked.nodeCount()); ++n)
        if (baked.hasHeldValue(n)) {
            heldUnknown[n] = uint32_t(leafCount + heldNode.size());
            heldNode.push_back(n);
        }
    const size_t unknowns = leafCount + heldNode.size();
    const bool encoded = options.encodedError && layout.space == ColorSpace::Srgb;
    if (unknowns + baked.nodeCount() >= size_t(INT_MAX) / 125)
        return limitExceeded("fit: " + std::to_string(unknowns) + " values are more than the fit handles");
    std::vector<double> average(unknowns * size_t(channels));
    for (size_t u = 0; u < unknowns; ++u) {
        float v[4];
        decodeValue(layout, u < leafCount ? baked.leafValue(uint32_t(u)) : baked.heldValue(heldNode[u - leafCount]), v);
        for (int c = 0; c < channels; ++c) average[size_t(channels) * u + size_t(c)] = double(v[c]);
    }

    // Samples: n per edge of each triangle, n² ≈ samplesPerCell · area / cell²,
    // the cell of the depth the triangle was baked at; α in that cell's units.
    const std::vector<uint8_t> depths = triangleDepths(input);
    std::vector<int> perEdge(tris.triangles.size(), 0);
    std::vector<double> cellOf(tris.triangles.size(), 0.0);
    for (size_t t = 0; t < tris.triangles.size(); ++t) {
        const RasterTriangle& tri = tris.triangles[t];
        bool finite = isFinite(tri[0]) && isFinite(tri[1]) && isFinite(tri[2]);
        for (const auto& uv : tris.cornerUvs[t]) finite = finite && std::isfinite(uv[0]) && std::isfinite(uv[1]);
        const double area = finite ? triangleArea(tri[0], tri[1], tri[2]) : 0.0;
        const int depth = std::min(depths.empty() ? input.depth : int(depths[t]), baked.maxDepth());
        cellOf[t] = input.root.cellEdge(depth);
        if (area > 0.0 && std::isfinite(area))
            perEdge[t] = int(std::clamp(std::ceil(std::sqrt(options.samplesPerCell * area) / cellOf[t]), 1.0, 32768.0));
    }
    uint64_t sampleCount = 0;
    for (int n : perEdge) sampleCount += uint64_t(n) * uint64_t(n);
    if (sampleCount >= uint64_t(UINT32_MAX) || sampleCount * sizeof(MixedSample) > OctreeLimits{}.maxMemoryBytes)
        return limitExceeded("fit: " + std::to_string(sampleCount) + " surface samples are more than the fit handles");

    // Per chunk of triangles (fixed bounds), its samples and their terms, concatenated in order.
    const size_t triChunks = (tris.triangles.size() + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
    std::vector<std::vector<MixedSample>> chunkSamples(triChunks);
    std::vector<std::vector<MixedTerm>> chunkTerms(triChunks);
    {
        const detail::MaterialColorSource colour({&input}, {&tris});
        tbb::parallel_for(size_t(0), triChunks, [&](size_t chunk) {
            SmoothStoredStencil stencils(baked);
            std::vector<StoredWeight> stencil;
            LatticeScratch scratch;
            std::vector<MixedSample>& out = chunkSamples[chunk];
            std::vector<MixedTerm>& terms = chunkTerms[chunk];
            const size_t end = std::min(tris.triangles.size(), (chunk + 1) * kTrianglesPerChunk);
            for (size_t t = chunk * kTrianglesPerChunk; t < end; ++t) {
                const int n = perEdge[t];
                if (n == 0) continue;
                const RasterTriangle& tri = tris.triangles[t];
                const double alpha =
                    triangleArea(tri[0], tri[1], tri[2]) / (double(n) * double(n) * cellOf[t] * cellOf[t]);
                for (int i = 0; i < n; ++i) {
                    latticeRow(tris, colour, uint32_t(t), n, i, scratch);
                    const std::vector<SurfaceSample>& centres = scratch.centres;
                    const std::vector<float>& colours = scratch.colours;
                    for (size_t q = 0; q < centres.size(); ++q) {
                        MixedSample s{};
                        s.first = terms.size();
                        s.alpha = float(alpha);
                        for (int c = 0; c < 4; ++c) s.colour[c] = colours[4 * q + size_t(c)];
                        // Dropped: a point whose own cell is not inside a leaf (on a cell face the bake gave the
                        // other side), or where the look-up has no colour.
                        const auto own = baked.locate(centres[q].position, baked.maxDepth());
                        if (own && own->kind == Octree::Location::Kind::Leaf &&
                            stencils.stencil(centres[q].position, stencil)) {
                            for (const StoredWeight& w : stencil) {
                                const uint32_t u = w.value < leafCount ? w.value : heldUnknown[w.value - leafCount];
                                terms.push_back({u, float(w.weight)});
                            }
                            s.count = uint32_t(terms.size() - s.first);
                        }
                        out.push_back(s);
                    }
                }
            }
        });
    }
    std::vector<MixedSample> samples;
    std::vector<MixedTerm> terms;
    {
        size_t ns = 0, nt = 0;
        for (size_t c = 0; c < triChunks; ++c) {
            ns += chunkSamples[c].size();
            nt += chunkTerms[c].size();
        }
        if (nt >= size_t(UINT32_MAX))
            return limitExceeded("fit: " + std::to_string(nt) + " stencil weights are more than the fit handles");
        samples.reserve(ns);
        terms.reserve(nt);
        for (size_t c = 0; c < triChunks; ++c) {
            const uint64_t offset = terms.size();
            for (MixedSample s : chunkSamples[c]) {
                s.first += offset;
                samples.push_back(s);
            }
            terms.insert(terms.end(), chunkTerms[c].begin(), chunkTerms[c].end());
            std::vector<MixedSample>().swap(chunkSamples[c]);
            std::vector<MixedTerm>().swap(chunkTerms[c]);
        }
    }
    // Which samples see each unknown (sample, term), in sample order: a counting sort.
    std::vector<uint32_t> seenFirst(unknowns + 1, 0);
    uint64_t dropped = 0;
    for (const MixedSample& s : samples) {
        if (s.count == 0) ++dropped;
        for (uint64_t t = s.first; t < s.first + s.count; ++t) ++seenFirst[terms[t].unknown + 1];
    }
    for (size_t u = 0; u < unknowns; ++u) seenFirst[u + 1] += seenFirst[u];
    std::vector<std::pair<uint32_t, uint32_t>> seen(seenFirst.back());
    {
        std::vector<uint32_t> next(seenFirst.begin(), seenFirst.end() - 1);
        for (size_t q = 0; q < samples.size(); ++q)
            for (uint64_t t = samples[q].first; t < samples[q].first + samples[q].count; ++t)
                seen[next[terms[t].unknown]++] = {uint32_t(q), uint32_t(t)};
    }

    std::vector<double> fitted = average;
    std::vector<int> iterations;
    std::vector<double> residual;
    // options.steps solves: each residual weighted at the look-up of the last
    // solve's values (the averages, first), the normal equations made and
    // solved, started from those values.
    for (int step = 0; step < (encoded ? options.steps : 1); ++step) {
        weighAtLookUp(samples, layout, encoded, [&](const MixedSample& s, int c) {
            double v = 0.0;
            for (uint64_t t = s.first; t < s.first + s.count; ++t)
                v += double(terms[t].phi) * fitted[size_t(channels) * terms[t].unknown + size_t(c)];
            return v;
        });

        // The normal equations, row by row: row u sums, over the samples that see
        // u in sample order, α w φ_u φ_m into column m of each unknown m they see.
        const int matrices = encoded ? channels : 1;
        const size_t rowChunks = (unknowns + kRowsPerChunk - 1) / kRowsPerChunk;
        std::vector<RowChunk> chunks(rowChunks);
        std::vector<double> rhs(unknowns * size_t(channels));
        tbb::enumerable_thread_specific<RowScratch> scratches;
        tbb::parallel_for(size_t(0), rowChunks, [&](size_t chunk) {
            RowScratch& scratch = scratches.local();
            if (scratch.stamp.empty()) {
                for (int mat = 0; mat < matrices; ++mat) scratch.acc[mat].assign(unknowns, 0.0);
                scratch.stamp.assign(unknowns, kNone);
            }
            RowChunk& out = chunks[chunk];
            const size_t end = std::min(unknowns, (chunk + 1) * kRowsPerChunk);
            for (size_t row = chunk * kRowsPerChunk; row < end; ++row) {
                const uint32_t u = uint32_t(row);
                scratch.touched.clear();
                auto touch = [&](uint32_t m) {
                    if (scratch.stamp[m] != u) {
                        scratch.stamp[m] = u;
                        scratch.touched.push_back(m);
                    }
                };
                double b[4] = {0, 0, 0, 0};
                for (uint32_t e = seenFirst[u]; e < seenFirst[u + 1]; ++e) {
                    const MixedSample& s = samples[seen[e].first];
                    const double w = double(s.alpha) * double(terms[seen[e].second].phi);
                    double wc[4] = {0, 0, 0, 0};
                    for (int ch = 0; ch < channels; ++ch) {
                        wc[ch] = w * s.weight[ch];
                        b[ch] += wc[ch] * double(s.colour[ch]);
                    }
                    for (uint64_t t = s.first; t < s.first + s.count; ++t) {
                        const uint32_t m = terms[t].unknown;
                        touch(m);
                        for (int mat = 0; mat < matrices; ++mat) scratch.acc[mat][m] += wc[mat] * double(terms[t].phi);
                    }
                }
                touch(u);
                for (int mat = 0; mat < matrices; ++mat) scratch.acc[mat][u] += options.lambda;
                for (int ch = 0; ch < channels; ++ch)
                    rhs[size_t(channels) * u + size_t(ch)] =
                        b[ch] + options.lambda * average[size_t(channels) * u + size_t(ch)];
                std::sort(scratch.touched.begin(), scratch.touched.end());
                for (uint32_t m : scratch.touched) {
                    out.columns.push_back(int(m));
                    for (int mat = 0; mat < matrices; ++mat) {
                        out.values[mat].push_back(scratch.acc[mat][m]);
                        scratch.acc[mat][m] = 0.0;
                    }
                }
                out.rowEntries.push_back(int(scratch.touched.size()));
            }
        });
        scratches.clear();
        const std::vector<double> current = fitted;  // the guess; fitted is the result
        OCTEX_RETURN_IF_ERROR(solveNormalEquations(chunks, unknowns, matrices, channels, rhs, current, options, fitted,
                                                   iterations, residual));
    }
    std::vector<std::pair<uint32_t, uint32_t>>().swap(seen);
    std::vector<uint32_t>().swap(seenFirst);

    // Clamp, encode into a copy of the tree (same shape), and the error of the values as stored.
    Octree tree = baked;
    uint64_t clamped = 0;
    std::vector<double> stored(fitted.size());
    for (size_t u = 0; u < unknowns; ++u) {
        float v[4];
        clamped += clampFitted(layout, fitted, average, u, v);
        StoredValue value{};
        encodeValue(layout, v, value.data());
        if (u < leafCount)
            tree.setLeafValue(uint32_t(u), value.data());
        else
            tree.setHeldValue(heldNode[u - leafCount], value.data());
        decodeValue(layout, value.data(), v);
        for (int c = 0; c < channels; ++c) stored[size_t(channels) * u + size_t(c)] = double(v[c]);
    }
    if (report) {
        report->leaves = leafCount;
        report->heldValues = heldNode.size();
        report->samples = samples.size() - dropped;
        report->droppedSamples = dropped;
        report->iterations = *std::max_element(iterations.begin(), iterations.end());
        report->residual = *std::max_element(residual.begin(), residual.end());
        report->clamped = clamped;
        report->errorBefore = mixedError(samples, terms, average, layout, encoded);
        report->errorAfter = mixedError(samples, terms, stored, layout, encoded);
    }
    return tree;
}

}  // namespace

Result<Octree> fitUvMaps(const Octree& baked, const BakeInput& input, const FitOptions& options, FitReport* report) {
    if (!(options.lambda > 0.0) || !std::isfinite(options.lambda))
        return invalidArgument("fit: lambda must be finite and > 0");
    if (!(options.samplesPerCell > 0.0) || !(options.samplesPerCell <= 1024.0))
        return invalidArgument("fit: samplesPerCell must be in (0, 1024]");
    if (!(options.tolerance > 0.0) || options.maxIterations < 1)
        return invalidArgument("fit: tolerance must be > 0 and maxIterations >= 1");
    if (options.steps < 1 || options.steps > 8) return invalidArgument("fit: steps must be in 1..8");
    OCTEX_RETURN_IF_ERROR(checkInput(baked, input));
    if (!isOneDepthBake(baked, input)) return fitMixedDepths(baked, input, options, report);
    OCTEX_ASSIGN_OR_RETURN(const detail::BakeTriangles tris, detail::bakeTriangles(input));
    const ChannelLayout& layout = baked.layout();
    const int channels = layout.channels;

    std::vector<LeafSample> collected = collectLeaves(baked);
    if (collected.size() >= size_t(INT_MAX) / 125)
        return limitExceeded("fit: " + std::to_string(collected.size()) + " leaves are more than the fit handles");
    const LeafIndex leaves(collected, input.depth);
    const size_t leafCount = leaves.size();

    // Samples: n per edge of each triangle, n² ≈ samplesPerCell · area / cell².
    const double cell = input.root.cellEdge(input.depth);
    std::vector<int> perEdge(tris.triangles.size(), 0);
    std::vector<uint64_t> first(tris.triangles.size() + 1, 0);
    for (size_t t = 0; t < tris.triangles.size(); ++t) {
        const RasterTriangle& tri = tris.triangles[t];
        bool finite = isFinite(tri[0]) && isFinite(tri[1]) && isFinite(tri[2]);
        for (const auto& uv : tris.cornerUvs[t]) finite = finite && std::isfinite(uv[0]) && std::isfinite(uv[1]);
        const double area = finite ? triangleArea(tri[0], tri[1], tri[2]) : 0.0;
        if (area > 0.0 && std::isfinite(area))
            perEdge[t] = int(std::clamp(std::ceil(std::sqrt(options.samplesPerCell * area) / cell), 1.0, 32768.0));
        first[t + 1] = first[t] + uint64_t(perEdge[t]) * uint64_t(perEdge[t]);
    }
    const uint64_t sampleCount = first.back();
    if (sampleCount >= uint64_t(UINT32_MAX) || sampleCount * sizeof(Sample) > OctreeLimits{}.maxMemoryBytes)
        return limitExceeded("fit: " + std::to_string(sampleCount) + " surface samples are more than the fit handles");
    std::vector<Sample> samples(sampleCount);
    {
        const detail::MaterialColorSource colour({&input}, {&tris});
        const SampleMaker maker(tris, input, leaves, colour);
        tbb::parallel_for(size_t(0), tris.triangles.size(), [&](size_t t) {
            const int n = perEdge[t];
            if (n == 0) return;
            const RasterTriangle& tri = tris.triangles[t];
            const double alpha = triangleArea(tri[0], tri[1], tri[2]) / (double(n) * double(n) * cell * cell);
            tbb::parallel_for(tbb::blocked_range<int>(0, n, 16), [&](const tbb::blocked_range<int>& rows) {
                LatticeScratch scratch;
                for (int i = rows.begin(); i != rows.end(); ++i)
                    maker.row(uint32_t(t), n, i, alpha,
                              samples.data() + first[t] + uint64_t(2 * n * i) - uint64_t(i) * uint64_t(i), scratch);
            });
        });
    }

    // The samples of each leaf (their own cell's), in sample order: a counting sort.
    std::vector<uint32_t> leafFirst(leafCount + 1, 0), byLeaf;
    uint64_t dropped = 0;
    for (const Sample& s : samples) {
        if (s.leaf == kNone)
            ++dropped;
        else
            ++leafFirst[s.leaf + 1];
    }
    for (size_t u = 0; u < leafCount; ++u) leafFirst[u + 1] += leafFirst[u];
    byLeaf.resize(leafFirst.back());
    {
        std::vector<uint32_t> next(leafFirst.begin(), leafFirst.end() - 1);
        for (size_t q = 0; q < samples.size(); ++q)
            if (samples[q].leaf != kNone) byLeaf[next[samples[q].leaf]++] = uint32_t(q);
    }

    // Today's averages: the start and the regularisation's target.
    std::vector<double> average(leafCount * size_t(channels));
    for (uint32_t u = 0; u < leafCount; ++u) {
        float v[4];
        decodeValue(layout, collected[leaves.collected(u)].value.data(), v);
        for (int c = 0; c < channels; ++c) average[size_t(channels) * u + size_t(c)] = double(v[c]);
    }
    const bool encoded = options.encodedError && layout.space == ColorSpace::Srgb;
    std::vector<double> fitted = average;
    std::vector<int> iterations;
    std::vector<double> residual;
    // options.steps solves: each residual weighted at the look-up of the last
    // solve's values (the averages, first), the normal equations made and
    // solved, started from those values.
    for (int step = 0; step < (encoded ? options.steps : 1); ++step) {
        weighAtLookUp(samples, layout, encoded, [&](const Sample& s, int c) {
            double v = 0.0;
            if (s.leaf != kNone)
                for (int n = 0; n < 27; ++n)
                    if (s.present >> n & 1u)
                        v += double(s.phi[n]) * fitted[size_t(channels) * leaves.neighbour(s.leaf, n) + size_t(c)];
            return v;
        });

        // The normal equations, row by row: row u gathers the samples of the
        // leaves around it (those whose stencil holds u); its columns are the
        // leaves within two cells, accumulated in a 5×5×5 block in sample order.
        // With the error in the stored encoding, each sRGB channel has its own
        // weights, so its own matrix; otherwise one matrix serves every channel.
        const int matrices = encoded ? channels : 1;
        const size_t rowChunks = (leafCount + kRowsPerChunk - 1) / kRowsPerChunk;
        std::vector<RowChunk> chunks(rowChunks);
        std::vector<double> rhs(leafCount * size_t(channels));
        tbb::parallel_for(size_t(0), rowChunks, [&](size_t chunk) {
            RowChunk& out = chunks[chunk];
            double acc[4][125];
            uint32_t column[125];
            std::pair<uint32_t, int> entries[125];
            const size_t end = std::min(leafCount, (chunk + 1) * kRowsPerChunk);
            for (size_t row = chunk * kRowsPerChunk; row < end; ++row) {
                const uint32_t u = uint32_t(row);
                for (int mat = 0; mat < matrices; ++mat) std::fill(acc[mat], acc[mat] + 125, 0.0);
                std::fill(column, column + 125, kNone);
                double b[4] = {0, 0, 0, 0};
                for (int n = 0; n < 27; ++n) {
                    const uint32_t c = leaves.neighbour(u, n);
                    if (c == kNone) continue;
                    const int dx = n % 3 - 1, dy = n / 3 % 3 - 1, dz = n / 9 - 1;
                    const int self = 26 - n;  // u in c's stencil
                    for (uint32_t q = leafFirst[c]; q < leafFirst[c + 1]; ++q) {
                        const Sample& s = samples[byLeaf[q]];
                        const double w = double(s.alpha) * double(s.phi[self]);
                        double wc[4] = {0, 0, 0, 0};
                        for (int ch = 0; ch < channels; ++ch) {
                            wc[ch] = w * double(s.weight[ch]);
                            b[ch] += wc[ch] * double(s.colour[ch]);
                        }
                        for (int m = 0; m < 27; ++m) {
                            if (!(s.present >> m & 1u)) continue;
                            const int slot = (dx + m % 3 + 1) + 5 * (dy + m / 3 % 3 + 1) + 25 * (dz + m / 9 + 1);
                            for (int mat = 0; mat < matrices; ++mat) acc[mat][slot] += wc[mat] * double(s.phi[m]);
                            column[slot] = leaves.neighbour(c, m);
                        }
                    }
                }
                for (int mat = 0; mat < matrices; ++mat) acc[mat][62] += options.lambda;
                column[62] = u;
                for (int ch = 0; ch < channels; ++ch)
                    rhs[size_t(channels) * u + size_t(ch)] =
                        b[ch] + options.lambda * average[size_t(channels) * u + size_t(ch)];
                int count = 0;
                for (int slot = 0; slot < 125; ++slot)
                    if (column[slot] != kNone) entries[count++] = {column[slot], slot};
                std::sort(entries, entries + count);
                for (int e = 0; e < count; ++e) {
                    out.columns.push_back(int(entries[e].first));
                    for (int mat = 0; mat < matrices; ++mat) out.values[mat].push_back(acc[mat][entries[e].second]);
                }
                out.rowEntries.push_back(count);
            }
        });
        const std::vector<double> current = fitted;  // the guess; fitted is the result
        OCTEX_RETURN_IF_ERROR(solveNormalEquations(chunks, leafCount, matrices, channels, rhs, current, options, fitted,
                                                   iterations, residual));
    }
    std::vector<uint32_t>().swap(byLeaf);
    std::vector<uint32_t>().swap(leafFirst);

    // Clamp, encode, and the error of the values as stored.
    uint64_t clamped = 0;
    std::vector<double> stored(fitted.size());
    for (uint32_t u = 0; u < leafCount; ++u) {
        float v[4];
        clamped += clampFitted(layout, fitted, average, u, v);
        LeafSample& leaf = collected[leaves.collected(u)];
        encodeValue(layout, v, leaf.value.data());
        decodeValue(layout, leaf.value.data(), v);
        for (int c = 0; c < channels; ++c) stored[size_t(channels) * u + size_t(c)] = double(v[c]);
    }
    if (report) {
        report->leaves = leafCount;
        report->samples = sampleCount - dropped;
        report->droppedSamples = dropped;
        report->iterations = *std::max_element(iterations.begin(), iterations.end());
        report->residual = *std::max_element(residual.begin(), residual.end());
        report->clamped = clamped;
        report->errorBefore = dataError(samples, average, layout, encoded, leaves);
        report->errorAfter = dataError(samples, stored, layout, encoded, leaves);
    }
    std::vector<Sample>().swap(samples);
    return rebuildOctree(layout, baked.root(), baked.maxDepth(), std::move(collected), collectNodeValues(baked));
}

}  // namespace octex
