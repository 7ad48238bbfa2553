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

// Leaf l's centroid: its stencil's leaf terms [first, first + count) in its
// chunk (count 0: no look-up there), and what the held values it reads add,
// per channel (linear light).
struct Point {
    uint32_t first = 0;
    uint32_t count = 0;
    float constant[4] = {0, 0, 0, 0};
};

struct Term {
    uint32_t leaf;
    float phi;
};

// The centroids of leaves [c · kPointsPerChunk, (c + 1) · kPointsPerChunk): the chunk every
// parallel step below works on.
struct Chunk {
    std::vector<Point> points;
    std::vector<Term> terms;
};
using Stencils = std::vector<Chunk>;

// Every leaf's centroid's stencil, in leaf order, by chunk.
Result<Stencils> makeStencils(const Octree& tree, const std::vector<std::array<double, 3>>& centroids) {
    const ChannelLayout& layout = tree.layout();
    const size_t leafCount = tree.leafCount();
    const size_t chunks = (centroids.size() + kPointsPerChunk - 1) / kPointsPerChunk;
    Stencils parts(chunks);
    tbb::enumerable_thread_specific<std::unique_ptr<SmoothStoredStencil>> stencils([&] {
        return std::make_unique<SmoothStoredStencil>(tree);
    });
    tbb::parallel_for(size_t(0), chunks, [&](size_t chunk) {
        SmoothStoredStencil& stencil = *stencils.local();
        std::vector<StoredWeight> weights;
        Chunk& out = parts[chunk];
        const size_t end = std::min(centroids.size(), (chunk + 1) * kPointsPerChunk);
        for (size_t q = chunk * kPointsPerChunk; q < end; ++q) {
            Point p;
            p.first = uint32_t(out.terms.size());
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
    size_t bytes = 0;
    for (const Chunk& part : parts) bytes += part.terms.size() * sizeof(Term) + part.points.size() * sizeof(Point);
    if (bytes > OctreeLimits{}.maxMemoryBytes)
        return limitExceeded("interpolate: stencils of " + std::to_string(bytes) + " bytes are more than it handles");
    return parts;
}

// L at point p over values x (leaf-major, `channels` each), every channel into v.
template <typename Value>
void lookUpAt(const Chunk& s, const Point& p, const std::vector<Value>& x, int channels, double* v) {
    for (int c = 0; c < channels; ++c) v[c] = double(p.constant[c]);
    for (uint32_t t = p.first; t < p.first + p.count; ++t) {
        const double phi = double(s.terms[t].phi);
        const Value* value = &x[size_t(channels) * s.terms[t].leaf];
        for (int c = 0; c < channels; ++c) v[c] += phi * double(value[c]);
    }
}

// f(chunk, l, v) for every leaf l with a look-up at its centroid, v that
// look-up over values x, in parallel over the chunks.
template <typename Value, typename F>
void forEachLookUp(const Stencils& s, size_t leafCount, const std::vector<Value>& x, int channels, F&& f) {
    tbb::parallel_for(size_t(0), s.size(), [&](size_t chunk) {
        const Chunk& part = s[chunk];
        const size_t first = chunk * kPointsPerChunk, end = std::min(leafCount, first + kPointsPerChunk);
        for (size_t l = first; l < end; ++l) {
            const Point& p = part.points[l - first];
            if (p.count == 0) continue;
            double v[4];
            lookUpAt(part, p, x, channels, v);
            f(chunk, l, v);
        }
    });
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
    std::vector<float> average(leafCount * size_t(channels));                     // decoded, linear
    std::vector<float> averageStored(report ? leafCount * size_t(channels) : 0);  // for the report's errors
    forEachLeaf(leafCount, [&](size_t l) {
        float v[4];
        decodeValue(layout, tree.leafValue(uint32_t(l)), v);
        std::copy(v, v + channels, &average[size_t(channels) * l]);
        if (report) decodeStoredScaled(layout, tree.leafValue(uint32_t(l)), &averageStored[size_t(channels) * l]);
    });
    OCTEX_ASSIGN_OR_RETURN(const Stencils s, makeStencils(tree, centroids));

    double lo, hi;
    storableRange(layout.type, lo, hi);
    const size_t chunks = (leafCount + kPointsPerChunk - 1) / kPointsPerChunk;
    std::vector<uint64_t> sampled(chunks, 0), clamped(chunks, 0);
    std::vector<double> errorBefore(chunks, 0.0), errorAfter(chunks, 0.0);
    // The iterates in single precision, as the look-up sums (half the memory traffic of the sweeps).
    std::vector<float> x = average, next = average;
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
        std::fill(clamped.begin(), clamped.end(), 0);
        forEachLookUp(s, leafCount, x, channels, [&](size_t chunk, size_t l, const double* v) {
            const size_t at = size_t(channels) * l;
            if (sweep == 0 && report) errorBefore[chunk] += storedError(layout, v, &averageStored[at]);
            for (int c = 0; c < channels; ++c) {
                const double want = double(x[at + size_t(c)]) + double(average[at + size_t(c)]) - v[c];
                const double kept = std::clamp(want, lo, hi);
                next[at + size_t(c)] = float(kept);
                if (kept != want) ++clamped[chunk];
            }
        });
        x.swap(next);
    }

    Octree out = tree;
    std::vector<float> stored(report ? x.size() : 0);  // the values as stored, for the report
    forEachLeaf(leafCount, [&](size_t l) {             // each leaf's own bytes
        float v[4];
        for (int c = 0; c < channels; ++c) v[c] = x[size_t(channels) * l + size_t(c)];
        StoredValue value{};
        encodeValue(layout, v, value.data());
        out.setLeafValue(uint32_t(l), value.data());
        if (stored.empty()) return;
        decodeValue(layout, value.data(), v);
        std::copy(v, v + channels, &stored[size_t(channels) * l]);
    });
    if (report) {
        forEachLookUp(s, leafCount, stored, channels, [&](size_t chunk, size_t l, const double* v) {
            ++sampled[chunk];
            errorAfter[chunk] += storedError(layout, v, &averageStored[size_t(channels) * l]);
            if (options.sweeps == 0) errorBefore[chunk] = errorAfter[chunk];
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
