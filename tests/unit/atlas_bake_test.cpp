// bakeAtlas (atlas_bake.h): the texels of a packed atlas read the texture at
// the surface points they show, and the gutters keep bilinear look-ups of the
// map free of seams. On the procedural sphere-shell texture and a
// latitude-longitude sphere cut into many charts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "atlas_meshes.h"
#include "octex/atlas.h"
#include "octex/atlas_bake.h"
#include "octex/mip.h"
#include "octex/procedural.h"
#include "octex/tree_edit.h"

namespace octex {
namespace {

using atlas_test::Mesh;

constexpr int kDepth = 6;

struct Baked {
    Octree tree;
    Atlas atlas;
    AtlasBake bake;
};

/// The sphere shell's cells with a smooth colour (a seam would show as a
/// step in it), with mip values for the filtered look-up.
Result<Octree> smoothSphereTexture() {
    OCTEX_ASSIGN_OR_RETURN(const Octree shell, makeSphereShellTexture(kDepth));
    std::vector<LeafSample> leaves = collectLeaves(shell);
    for (LeafSample& leaf : leaves) {
        const std::array<double, 3> p = shell.root().cellCenter(leaf.cell);
        const float colour[3] = {float(0.5 + 0.4 * std::sin(3.0 * p[0])), float(0.5 + 0.4 * std::cos(2.0 * p[1])),
                                 float(0.5 + 0.4 * p[2])};
        encodeValue(shell.layout(), colour, leaf.value.data());
    }
    OCTEX_ASSIGN_OR_RETURN(Octree tree, buildOctree(shell.layout(), shell.root(), shell.maxDepth(), std::move(leaves)));
    computeMipValues(tree);
    return tree;
}

/// The sphere's atlas at one texel per finest cell, baked; charts kept small
/// (a tight angle) so the surface has many seams.
Baked bakeSphere(double radiusScale = 1.0) {
    Result<Octree> tree = smoothSphereTexture();
    EXPECT_TRUE(tree.isOk());
    Mesh m = atlas_test::sphere(24, 48);
    for (auto& p : m.positions)
        for (float& x : p) x = float(x * radiusScale);
    AtlasOptions options;
    options.charts.maxNormalAngleDegrees = 30.0;
    options.pack.texelsPerUnit = 1.0 / tree->root().cellEdge(kDepth);
    Result<Atlas> atlas = makeAtlas(m.positions, m.triangles, options);
    EXPECT_TRUE(atlas.isOk()) << atlas.status().message();
    const OctreeAccess access(*tree);
    Result<AtlasBake> bake = bakeAtlas(access, atlas->segmentation, atlas->param, atlas->packing);
    EXPECT_TRUE(bake.isOk()) << bake.status().message();
    return {std::move(*tree), std::move(*atlas), std::move(*bake)};
}

/// The map's bilinear look-up at texel-space point (x, y) (texel centres at + ½), clamped to the edge.
std::array<float, 3> bilinear(const AtlasBake& bake, uint32_t map, double x, double y) {
    const double fx = x - 0.5, fy = y - 0.5;
    const int64_t x0 = int64_t(std::floor(fx)), y0 = int64_t(std::floor(fy));
    const double ax = fx - double(x0), ay = fy - double(y0);
    std::array<float, 3> out{{0.0f, 0.0f, 0.0f}};
    for (int dy = 0; dy <= 1; ++dy)
        for (int dx = 0; dx <= 1; ++dx) {
            const int64_t tx = std::clamp<int64_t>(x0 + dx, 0, bake.size - 1);
            const int64_t ty = std::clamp<int64_t>(y0 + dy, 0, bake.size - 1);
            const double w = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
            const float* v = bake.maps[map].data() + (size_t(ty) * bake.size + size_t(tx)) * bake.channels;
            for (int c = 0; c < 3; ++c) out[size_t(c)] += float(w * v[c]);
        }
    return out;
}

TEST(AtlasBake, TexelsReadTheSurfaceTheyShow) {
    const Baked b = bakeSphere();
    ASSERT_GT(b.atlas.param.charts.size(), 20u);
    const OctreeAccess access(b.tree);
    Sampler sampler(access);
    const Packing& packing = b.atlas.packing;
    // Every chart triangle: the texels whose centres it holds hold the look-up at
    // the point of the same barycentrics on the surface triangle.
    uint64_t checked = 0;
    for (size_t c = 0; c < b.atlas.param.charts.size(); ++c) {
        const ChartUv& chart = b.atlas.param.charts[c];
        const PackedChart& packed = packing.charts[c];
        for (const auto& corners : chart.corners) {
            std::array<std::array<double, 2>, 3> t;
            std::array<Vec3d, 3> p;
            for (int i = 0; i < 3; ++i) {
                t[size_t(i)] = packed.texels[corners[size_t(i)]];
                p[size_t(i)] = b.atlas.segmentation.weldedPositions[chart.vertices[corners[size_t(i)]]];
            }
            const double area = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
            const int64_t x0 = int64_t(std::floor(std::min({t[0][0], t[1][0], t[2][0]})));
            const int64_t x1 = int64_t(std::ceil(std::max({t[0][0], t[1][0], t[2][0]})));
            const int64_t y0 = int64_t(std::floor(std::min({t[0][1], t[1][1], t[2][1]})));
            const int64_t y1 = int64_t(std::ceil(std::max({t[0][1], t[1][1], t[2][1]})));
            for (int64_t y = y0; y < y1; ++y)
                for (int64_t x = x0; x < x1; ++x) {
                    const double cx = double(x) + 0.5, cy = double(y) + 0.5;
                    std::array<double, 3> l;
                    for (int i = 0; i < 3; ++i) {
                        const auto& a = t[size_t((i + 1) % 3)];
                        const auto& z = t[size_t((i + 2) % 3)];
                        l[size_t(i)] = ((z[0] - a[0]) * (cy - a[1]) - (cx - a[0]) * (z[1] - a[1])) / area;
                    }
                    // Strictly inside only: a centre on an edge may belong to the neighbour.
                    if (l[0] <= 1e-9 || l[1] <= 1e-9 || l[2] <= 1e-9) continue;
                    Vec3d q{{0.0, 0.0, 0.0}};
                    for (int i = 0; i < 3; ++i)
                        for (int a = 0; a < 3; ++a) q[size_t(a)] += l[size_t(i)] * p[size_t(i)][size_t(a)];
                    float want[3];
                    ASSERT_TRUE(sampler.sample(q, 1.0 / packing.texelsPerUnit, Filter::Smooth, want).isOk());
                    const size_t texel = size_t(y) * packing.size + size_t(x);
                    ASSERT_EQ(b.bake.kinds[packed.map][texel], AtlasTexel::Footprint);
                    const float* got = b.bake.maps[packed.map].data() + texel * b.bake.channels;
                    for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(got[ch], want[ch], 1e-5) << "chart " << c;
                    ++checked;
                }
        }
    }
    EXPECT_GT(checked, b.bake.footprintTexels / 2);
    EXPECT_EQ(b.bake.uncolouredTexels, 0u);
    EXPECT_GT(b.bake.gutterTexels, 0u);
}

/// Level `level` of the maps' mipmap: each texel the mean of the 2×2 below
/// it (empty texels as 0, as a viewer's mipmaps see them).
AtlasBake mipLevel(const AtlasBake& bake, int level) {
    AtlasBake out = bake;
    for (int l = 0; l < level; ++l) {
        const uint32_t n = out.size / 2;
        for (auto& map : out.maps) {
            std::vector<float> half(size_t(n) * n * out.channels, 0.0f);
            for (uint32_t y = 0; y < n; ++y)
                for (uint32_t x = 0; x < n; ++x)
                    for (uint32_t c = 0; c < out.channels; ++c) {
                        float sum = 0.0f;
                        for (uint32_t d = 0; d < 4; ++d)
                            sum += map[(size_t(2 * y + d / 2) * out.size + 2 * x + d % 2) * out.channels + c];
                        half[(size_t(y) * n + x) * out.channels + c] = sum / 4.0f;
                    }
            map = std::move(half);
        }
        out.size = n;
    }
    return out;
}

/// The mean error (summed over R, G, B) of the maps' bilinear look-ups at
/// random surface points against the texture's point look-ups there (the
/// colour the surface has; smooth, so a coarser level only blurs it a little),
/// at mip level `level` (its texels 2^level of the map's across), for points
/// within one texel of that level of a chart's boundary and for points over
/// two inside.
struct SeamErrors {
    double near = 0.0, inside = 0.0;
    uint64_t nearCount = 0, insideCount = 0;
};

SeamErrors seamErrors(const Baked& b, const AtlasBake& full, int level) {
    const AtlasBake bake = mipLevel(full, level);
    const double scale = 1.0 / double(1 << level);
    const OctreeAccess access(b.tree);
    Sampler sampler(access);
    const Packing& packing = b.atlas.packing;
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    SeamErrors out;
    for (size_t c = 0; c < b.atlas.param.charts.size(); ++c) {
        const ChartUv& chart = b.atlas.param.charts[c];
        const PackedChart& packed = packing.charts[c];
        // The chart's boundary edges in texel space (edges of one chart triangle).
        std::vector<uint64_t> edges;
        auto key = [](uint32_t a, uint32_t z) { return a < z ? (uint64_t(a) << 32) | z : (uint64_t(z) << 32) | a; };
        for (const auto& k : chart.corners)
            for (int e = 0; e < 3; ++e) edges.push_back(key(k[size_t(e)], k[size_t((e + 1) % 3)]));
        std::sort(edges.begin(), edges.end());
        std::vector<std::array<std::array<double, 2>, 2>> boundary;
        for (size_t i = 0; i < edges.size(); ++i) {
            const bool shared =
                (i > 0 && edges[i - 1] == edges[i]) || (i + 1 < edges.size() && edges[i + 1] == edges[i]);
            if (!shared)
                boundary.push_back({packed.texels[uint32_t(edges[i] >> 32)],
                                    packed.texels[uint32_t(edges[i] & 0xffffffffu)]});
        }
        for (const auto& k : chart.corners) {
            for (int sample = 0; sample < 8; ++sample) {
                double l1 = unit(random), l2 = unit(random);
                if (l1 + l2 > 1.0) l1 = 1.0 - l1, l2 = 1.0 - l2;
                const double l[3] = {1.0 - l1 - l2, l1, l2};
                std::array<double, 2> t{{0.0, 0.0}};
                Vec3d q{{0.0, 0.0, 0.0}};
                for (int i = 0; i < 3; ++i) {
                    const auto& tv = packed.texels[k[size_t(i)]];
                    const Vec3d& pv = b.atlas.segmentation.weldedPositions[chart.vertices[k[size_t(i)]]];
                    t[0] += l[i] * tv[0], t[1] += l[i] * tv[1];
                    for (int a = 0; a < 3; ++a) q[size_t(a)] += l[i] * pv[size_t(a)];
                }
                double distance = 1e30;
                for (const auto& e : boundary) {
                    const double ex = e[1][0] - e[0][0], ey = e[1][1] - e[0][1];
                    const double s = std::clamp(((t[0] - e[0][0]) * ex + (t[1] - e[0][1]) * ey) /
                                                    std::max(ex * ex + ey * ey, 1e-300),
                                                0.0, 1.0);
                    distance = std::min(distance, std::hypot(t[0] - e[0][0] - s * ex, t[1] - e[0][1] - s * ey));
                }
                float want[3];
                EXPECT_TRUE(sampler.sample(q, Filter::Smooth, want).isOk());
                const std::array<float, 3> got = bilinear(bake, packed.map, t[0] * scale, t[1] * scale);
                double error = 0.0;
                for (int ch = 0; ch < 3; ++ch) error += std::abs(double(got[size_t(ch)]) - want[ch]);
                distance *= scale;
                if (distance < 1.0)
                    out.near += error, ++out.nearCount;
                else if (distance > 2.0)
                    out.inside += error, ++out.insideCount;
            }
        }
    }
    out.near /= double(std::max<uint64_t>(out.nearCount, 1));
    out.inside /= double(std::max<uint64_t>(out.insideCount, 1));
    return out;
}

/// The bake with its gutter texels replaced: by 0, or by a copy of the
/// nearest footprint texel (the usual edge-padding, for comparison).
AtlasBake withGutter(const AtlasBake& bake, bool copyEdge) {
    AtlasBake out = bake;
    const int64_t n = bake.size;
    for (size_t m = 0; m < bake.maps.size(); ++m)
        for (int64_t y = 0; y < n; ++y)
            for (int64_t x = 0; x < n; ++x) {
                const size_t texel = size_t(y * n + x);
                if (bake.kinds[m][texel] != AtlasTexel::Gutter) continue;
                float* v = out.maps[m].data() + texel * bake.channels;
                std::fill(v, v + bake.channels, 0.0f);
                if (!copyEdge) continue;
                int64_t best = -1, bestDistance = 1 << 30;
                for (int64_t dy = -4; dy <= 4; ++dy)
                    for (int64_t dx = -4; dx <= 4; ++dx) {
                        const int64_t sx = x + dx, sy = y + dy;
                        if (sx < 0 || sy < 0 || sx >= n || sy >= n) continue;
                        if (bake.kinds[m][size_t(sy * n + sx)] != AtlasTexel::Footprint) continue;
                        const int64_t d = dx * dx + dy * dy;
                        if (d < bestDistance) bestDistance = d, best = sy * n + sx;
                    }
                if (best >= 0) std::copy_n(bake.maps[m].data() + size_t(best) * bake.channels, bake.channels, v);
            }
    return out;
}

TEST(AtlasBake, BilinearLookUpsShowNoSeams) {
    // Points within a texel of a chart's boundary read gutter texels, the more
    // so at coarser mip levels: they must be no worse than points inside. The
    // same measure must see a gutter left black (so the test can fail), and
    // the gutter must beat a copy of the edge texel.
    const Baked b = bakeSphere();
    const AtlasBake black = withGutter(b.bake, false), copied = withGutter(b.bake, true);
    for (const int level : {0, 1}) {
        SCOPED_TRACE(level);
        const SeamErrors real = seamErrors(b, b.bake, level);
        ASSERT_GT(real.nearCount, 1000u);
        ASSERT_GT(real.insideCount, 1000u);
        EXPECT_LT(real.near, 1.5 * real.inside) << "near the seams " << real.near << ", inside " << real.inside;
        const SeamErrors blackErrors = seamErrors(b, black, level), copiedErrors = seamErrors(b, copied, level);
        EXPECT_GT(blackErrors.near, 1.5 * blackErrors.inside)
            << "black gutter: near " << blackErrors.near << ", inside " << blackErrors.inside;
        EXPECT_LE(real.near, copiedErrors.near) << "edge copies: near " << copiedErrors.near << ", ours " << real.near;
        std::printf("level %d: seams %.4f inside %.4f; black gutter seams %.4f; edge copies seams %.4f\n", level,
                    real.near, real.inside, blackErrors.near, copiedErrors.near);
    }
}

TEST(AtlasBake, SurfaceWithoutColourIsCounted) {
    // A sphere twice the texture's: its surface lies where the texture has no cells.
    const Baked b = bakeSphere(2.0);
    EXPECT_EQ(b.bake.uncolouredTexels, b.bake.footprintTexels);
    EXPECT_NEAR(b.bake.uncolouredArea / b.bake.surfaceArea, 1.0, 0.02);
    const Baked same = bakeSphere(1.0);
    EXPECT_EQ(same.bake.uncolouredTexels, 0u);
}

TEST(AtlasBake, RefusesMismatchedInputs) {
    Baked b = bakeSphere();
    const OctreeAccess access(b.tree);
    Packing packing = b.atlas.packing;
    packing.charts.pop_back();
    EXPECT_EQ(bakeAtlas(access, b.atlas.segmentation, b.atlas.param, packing).status().code(), Errc::InvalidArgument);
    packing = b.atlas.packing;
    packing.charts[0].map = packing.mapCount;
    EXPECT_EQ(bakeAtlas(access, b.atlas.segmentation, b.atlas.param, packing).status().code(), Errc::InvalidArgument);
    packing = b.atlas.packing;
    packing.charts[0].box = {{0, 0, 1, 1}};
    EXPECT_EQ(bakeAtlas(access, b.atlas.segmentation, b.atlas.param, packing).status().code(), Errc::InvalidArgument);
}

}  // namespace
}  // namespace octex
