// interpolateAverages: each centroid's stencil over the leaves, then projected Richardson sweeps.
#include "octex/interpolate_averages.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "octex/lookup.h"
#include "octex/tree_edit.h"

namespace octex {

namespace {

constexpr size_t kPointsPerChunk = 4096;

// Leaf l's centroid: its stencil's leaf terms [first, first + count) (count
// 0: no look-up there), and what the held values it reads add, per channel
// (linear light).
struct Point {
    uint64_t first = 0;
    uint32_t count = 0;
    float constant[4] = {0, 0, 0, 0};
};

struct Term {
    uint32_t leaf;
    float phi;
};

struct Stencils {
    std::vector<Point> points;
    std::vector<Term> terms;
};

// Every leaf's centroid's stencil, in leaf order (fixed chunks, concatenated).
Result<Stencils> makeStencils(const Octree& tree, const std::vector<std::array<double, 3>>& centroids) {
    const ChannelLayout& layout = tree.layout();
    const size_t leafCount = tree.leafCount();
    const size_t chunks = (centroids.size() + kPointsPerChunk - 1) / kPointsPerChunk;
    std::vector<Stencils> parts(chunks);
    tbb::enumerable_thread_specific<std::unique_ptr<SmoothStoredStencil>> stencils([&] {
        return std::make_unique<SmoothStoredStencil>(tree);
    });
    tbb::parallel_for(size_t(0), chunks, [&](size_t chunk) {
        SmoothStoredStencil& stencil = *stencils.local();
        std::vector<StoredWeight> weights;
        Stencils& out = parts[chunk];
        const size_t end = std::min(centroids.size(), (chunk + 1) * kPointsPerChunk);
        for (size_t q = chunk * kPointsPerChunk; q < end; ++q) {
            Point p;
            p.first = out.terms.size();
            if (stencil.stencil(centroids[q], weights)) {
                for (const StoredWeight& w : weights) {
                    if (w.value < leafCount) {
                        out.terms.push_back({w.value, float(w.weight)});
                        continue;
                    }
                    float held[4];
                    decodeValue(layout, tree.heldValue(Octree::NodeIndex(w.value - leafCount)), held);
                    for (int c = 0; c < layout.channels; ++c) p.constant[c] += float(w.weight) * held[c];
                }
                p.count = uint32_t(out.terms.size() - p.first);
            }
            out.points.push_back(p);
        }
    });
    Stencils all;
    size_t points = 0, terms = 0;
    for (const Stencils& part : parts) {
        points += part.points.size();
        terms += part.terms.size();
    }
    if (terms * sizeof(Term) + points * sizeof(Point) > OctreeLimits{}.maxMemoryBytes)
        return limitExceeded("interpolate: " + std::to_string(terms) + " stencil weights are more than it handles");
    all.points.reserve(points);
    all.terms.reserve(terms);
    for (Stencils& part : parts) {
        const uint64_t offset = all.terms.size();
        for (Point p : part.points) {
            p.first += offset;
            all.points.push_back(p);
        }
        all.terms.insert(all.terms.end(), part.terms.begin(), part.terms.end());
        std::vector<Point>().swap(part.points);
        std::vector<Term>().swap(part.terms);
    }
    return all;
}

// L at point p over values x (leaf-major, `channels` each), every channel into v.
void lookUpAt(const Stencils& s, const Point& p, const std::vector<double>& x, int channels, double* v) {
    for (int c = 0; c < channels; ++c) v[c] = double(p.constant[c]);
    for (uint64_t t = p.first; t < p.first + p.count; ++t) {
        const double phi = double(s.terms[t].phi);
        const double* value = &x[size_t(channels) * s.terms[t].leaf];
        for (int c = 0; c < channels; ++c) v[c] += phi * value[c];
    }
}

// Linear value v of channel c in the stored encoding scaled to [0,1] (DESIGN.md §12.1).
double storedScaled(const ChannelLayout& layout, int c, double v) {
    return layout.isSrgbChannel(c) ? double(linearToSrgb(float(std::clamp(v, 0.0, 1.0)))) : v;
}

// |L_l − a_l| in the stored encoding, summed over the channels (v: L_l;
// averageStored: a_l as decodeStoredScaled gives it).
double storedError(const ChannelLayout& layout, const double* v, const float* averageStored) {
    double e = 0.0;
    for (int c = 0; c < layout.channels; ++c) e += std::abs(storedScaled(layout, c, v[c]) - double(averageStored[c]));
    return e;
}

// f(l) for every leaf l, in parallel over fixed chunks.
template <typename F>
void forEachLeaf(size_t leafCount, F&& f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, leafCount, kPointsPerChunk),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t l = r.begin(); l != r.end(); ++l) f(l);
                      });
}

// Sums of per-chunk sums, in chunk order.
template <typename T>
T total(const std::vector<T>& perChunk) {
    T sum = 0;
    for (T v : perChunk) sum += v;
    return sum;
}

}  // namespace

Result<Octree> interpolateAverages(const Octree& tree, const std::vector<std::array<double, 3>>& centroids,
                                   const InterpolateOptions& options, InterpolateReport* report) {
    if (options.sweeps < 0 || options.sweeps > 64) return invalidArgument("interpolate: sweeps must be in 0..64");
    const ChannelLayout& layout = tree.layout();
    const int channels = layout.channels;
    const size_t leafCount = tree.leafCount();
    if (centroids.size() != leafCount)
        return invalidArgument("interpolate: " + std::to_string(centroids.size()) + " centroids for " +
                               std::to_string(leafCount) + " leaves");
    std::vector<double> average(leafCount * size_t(channels));
    std::vector<float> averageStored(leafCount * size_t(channels));
    forEachLeaf(leafCount, [&](size_t l) {
        float v[4];
        decodeValue(layout, tree.leafValue(uint32_t(l)), v);
        for (int c = 0; c < channels; ++c) average[size_t(channels) * l + size_t(c)] = double(v[c]);
        decodeStoredScaled(layout, tree.leafValue(uint32_t(l)), &averageStored[size_t(channels) * l]);
    });
    OCTEX_ASSIGN_OR_RETURN(const Stencils s, makeStencils(tree, centroids));

    double lo, hi;
    storableRange(layout.type, lo, hi);
    const size_t chunks = (leafCount + kPointsPerChunk - 1) / kPointsPerChunk;
    std::vector<uint64_t> sampled(chunks, 0), clamped(chunks, 0);
    std::vector<double> errorBefore(chunks, 0.0), errorAfter(chunks, 0.0);
    std::vector<double> x = average, next = average;
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
        tbb::parallel_for(size_t(0), chunks, [&](size_t chunk) {
            clamped[chunk] = 0;
            const size_t end = std::min(leafCount, (chunk + 1) * kPointsPerChunk);
            for (size_t l = chunk * kPointsPerChunk; l < end; ++l) {
                const Point& p = s.points[l];
                if (p.count == 0) continue;
                double v[4];
                lookUpAt(s, p, x, channels, v);
                const size_t at = size_t(channels) * l;
                if (sweep == 0) errorBefore[chunk] += storedError(layout, v, &averageStored[at]);
                for (int c = 0; c < channels; ++c) {
                    const double want = x[at + size_t(c)] + average[at + size_t(c)] - v[c];
                    next[at + size_t(c)] = std::clamp(want, lo, hi);
                    if (next[at + size_t(c)] != want) ++clamped[chunk];
                }
            }
        });
        x.swap(next);
    }

    Octree out = tree;
    std::vector<double> stored(x.size());
    forEachLeaf(leafCount, [&](size_t l) {  // each leaf's own bytes
        float v[4];
        for (int c = 0; c < channels; ++c) v[c] = float(x[size_t(channels) * l + size_t(c)]);
        StoredValue value{};
        encodeValue(layout, v, value.data());
        out.setLeafValue(uint32_t(l), value.data());
        decodeValue(layout, value.data(), v);
        for (int c = 0; c < channels; ++c) stored[size_t(channels) * l + size_t(c)] = double(v[c]);
    });
    if (report) {
        tbb::parallel_for(size_t(0), chunks, [&](size_t chunk) {
            const size_t end = std::min(leafCount, (chunk + 1) * kPointsPerChunk);
            for (size_t l = chunk * kPointsPerChunk; l < end; ++l) {
                const Point& p = s.points[l];
                if (p.count == 0) continue;
                double v[4];
                lookUpAt(s, p, stored, channels, v);
                ++sampled[chunk];
                errorAfter[chunk] += storedError(layout, v, &averageStored[size_t(channels) * l]);
                if (options.sweeps == 0) errorBefore[chunk] = errorAfter[chunk];
            }
        });
        report->leaves = leafCount;
        report->points = total(sampled);
        report->unsampled = leafCount - report->points;
        report->clamped = options.sweeps > 0 ? total(clamped) : 0;
        const double values = double(std::max<uint64_t>(report->points, 1) * uint64_t(channels));
        report->errorBefore = total(errorBefore) / values;
        report->errorAfter = total(errorAfter) / values;
    }
    return out;
}

}  // namespace octex
