// The generated sample asset (lib/sample_asset), its glTF writer and the image adapter.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "octex/gltf_write.h"
#include "octex/image_io.h"
#include "octex/mesh.h"
#include "octex/sample_asset.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;
using Vec3 = std::array<double, 3>;

const SampleAssetOptions kOptionSets[] = {{1024, 8}, {64, 1}, {256, 3}, {128, 16}};

const SampleAsset& defaultAsset() {
    static const SampleAsset asset = [] {
        Result<SampleAsset> r = makeSampleAsset({});
        EXPECT_TRUE(r.isOk()) << r.status().message();
        return std::move(r).value();
    }();
    return asset;
}

SampleAsset make(const SampleAssetOptions& options) {
    Result<SampleAsset> r = makeSampleAsset(options);
    EXPECT_TRUE(r.isOk()) << r.status().message();
    return r.isOk() ? std::move(r).value() : SampleAsset{};
}

std::string describe(const SampleAssetOptions& o) {
    return "textureSize " + std::to_string(o.textureSize) + ", tessellation " + std::to_string(o.tessellation);
}

using octex::test_support::ScratchDir;

Vec3 toDouble(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double length(const Vec3& a) { return std::sqrt(dot(a, a)); }

double uvSignedArea(const TriangleMesh& m, const std::array<uint32_t, 3>& t) {
    const auto &a = m.uvs[t[0]], &b = m.uvs[t[1]], &c = m.uvs[t[2]];
    return 0.5 * ((double(b[0]) - a[0]) * (double(c[1]) - a[1]) - (double(c[0]) - a[0]) * (double(b[1]) - a[1]));
}

/// Union-find over vertex indices.
struct Components {
    std::vector<uint32_t> parent;
    explicit Components(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    uint32_t find(uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void join(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
    size_t count() {
        std::set<uint32_t> roots;
        for (uint32_t i = 0; i < parent.size(); ++i) roots.insert(find(i));
        return roots.size();
    }
};

/// Vertex ids welded by exact position (seam vertices are duplicates).
std::vector<uint32_t> weldByPosition(const TriangleMesh& m, size_t* uniqueCount) {
    std::map<std::array<float, 3>, uint32_t> ids;
    std::vector<uint32_t> welded(m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i)
        welded[i] = ids.emplace(m.positions[i], static_cast<uint32_t>(ids.size())).first->second;
    *uniqueCount = ids.size();
    return welded;
}

double idealVolume() {
    const auto& h = kSampleAssetInnerHalfExtents;
    const double r = kSampleAssetRadius, pi = 3.14159265358979323846;
    return 8 * h[0] * h[1] * h[2] + 8 * r * (h[0] * h[1] + h[1] * h[2] + h[2] * h[0]) +
           2 * pi * r * r * (h[0] + h[1] + h[2]) + 4.0 / 3.0 * pi * r * r * r;
}

double meshVolume(const TriangleMesh& m) {
    double v = 0;
    for (const auto& t : m.triangles)
        v += dot(toDouble(m.positions[t[0]]), cross(toDouble(m.positions[t[1]]), toDouble(m.positions[t[2]]))) / 6.0;
    return v;
}

// ---------------------------------------------------------------------------

TEST(SampleAsset, RejectsOptionsOutOfRange) {
    for (SampleAssetOptions o : {SampleAssetOptions{63, 8}, SampleAssetOptions{8193, 8}, SampleAssetOptions{1024, 0},
                                 SampleAssetOptions{1024, 65}, SampleAssetOptions{-1, -1}}) {
        Result<SampleAsset> r = makeSampleAsset(o);
        ASSERT_FALSE(r.isOk()) << describe(o);
        EXPECT_EQ(r.status().code(), Errc::InvalidArgument);
    }
}

TEST(SampleAsset, MeshIsConsistent) {
    for (const SampleAssetOptions& o : kOptionSets) {
        SCOPED_TRACE(describe(o));
        const SampleAsset asset = make(o);
        const TriangleMesh& m = asset.mesh;
        ASSERT_TRUE(validateMesh(m).isOk());
        ASSERT_GT(m.triangleCount(), 0u);
        ASSERT_EQ(m.normals.size(), m.vertexCount());
        ASSERT_EQ(m.uvs.size(), m.vertexCount());
        for (const auto& t : m.triangles)
            for (uint32_t i : t) ASSERT_LT(i, m.vertexCount());
        for (const auto& n : m.normals) ASSERT_NEAR(length(toDouble(n)), 1.0, 1e-6);
        for (const auto& uv : m.uvs) {
            ASSERT_GE(uv[0], 0.0f);
            ASSERT_LE(uv[0], 1.0f);
            ASSERT_GE(uv[1], 0.0f);
            ASSERT_LE(uv[1], 1.0f);
        }
        double uvSign = 0;
        for (size_t ti = 0; ti < m.triangles.size(); ++ti) {
            const auto& t = m.triangles[ti];
            const Vec3 a = toDouble(m.positions[t[0]]), b = toDouble(m.positions[t[1]]),
                       c = toDouble(m.positions[t[2]]);
            const Vec3 g = cross(sub(b, a), sub(c, a));
            ASSERT_GT(length(g), 1e-8) << "degenerate triangle " << ti;
            // Counter-clockwise seen from outside: the geometric normal agrees with the vertex normals.
            for (uint32_t i : t) ASSERT_GT(dot(g, toDouble(m.normals[i])) / length(g), 0.7) << "triangle " << ti;
            const double area = uvSignedArea(m, t);
            ASSERT_GT(std::abs(area), 1e-10) << "degenerate UV triangle " << ti;
            if (uvSign == 0) uvSign = area;
            ASSERT_GT(area * uvSign, 0) << "UV triangle " << ti << " is flipped";
        }
        // The box is centred on the origin with the documented outer extents.
        const Aabb box = m.bounds();
        for (int a = 0; a < 3; ++a) {
            const double H = kSampleAssetInnerHalfExtents[static_cast<size_t>(a)] + kSampleAssetRadius;
            EXPECT_NEAR(box.max[static_cast<size_t>(a)], H, 1e-6);
            EXPECT_NEAR(box.min[static_cast<size_t>(a)], -H, 1e-6);
        }
    }
}

TEST(SampleAsset, SurfaceIsClosedOrientedAndConnected) {
    for (const SampleAssetOptions& o : kOptionSets) {
        SCOPED_TRACE(describe(o));
        const SampleAsset asset = make(o);
        const TriangleMesh& m = asset.mesh;
        size_t vertices = 0;
        const std::vector<uint32_t> w = weldByPosition(m, &vertices);
        EXPECT_LT(vertices, m.vertexCount()) << "seams duplicate their vertices";

        // Every welded edge is used by exactly two triangles, once in each direction.
        std::map<std::pair<uint32_t, uint32_t>, int> directed;
        for (const auto& t : m.triangles)
            for (int e = 0; e < 3; ++e) {
                const uint32_t a = w[t[static_cast<size_t>(e)]], b = w[t[static_cast<size_t>((e + 1) % 3)]];
                ASSERT_NE(a, b) << "an edge collapses when welded";
                ++directed[{a, b}];
            }
        size_t edges = 0;
        for (const auto& [edge, uses] : directed) {
            ASSERT_EQ(uses, 1) << "edge used twice in the same direction";
            ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "boundary edge: the surface has a hole";
            if (edge.first < edge.second) ++edges;
        }
        // A closed surface of genus 0: V - E + F = 2.
        EXPECT_EQ(static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(m.triangleCount()), 2);

        Components surface(vertices);
        for (const auto& t : m.triangles) {
            surface.join(w[t[0]], w[t[1]]);
            surface.join(w[t[1]], w[t[2]]);
        }
        EXPECT_EQ(surface.count(), 1u);

        // Outward orientation and the right shape: the volume is the rounded box's, a little under it.
        const double volume = meshVolume(m), ideal = idealVolume();
        EXPECT_LT(volume, ideal);
        EXPECT_GT(volume, 0.97 * ideal);
    }
    EXPECT_NEAR(meshVolume(defaultAsset().mesh), idealVolume(), 0.002 * idealVolume());
}

TEST(SampleAsset, HasSixIslandsMatchingTheLayout) {
    for (const SampleAssetOptions& o : kOptionSets) {
        SCOPED_TRACE(describe(o));
        const SampleAsset asset = make(o);
        const TriangleMesh& m = asset.mesh;
        // Connected components in UV space: triangles sharing vertices (a seam duplicates them).
        Components uv(m.vertexCount());
        for (const auto& t : m.triangles) {
            uv.join(t[0], t[1]);
            uv.join(t[1], t[2]);
        }
        EXPECT_EQ(uv.count(), static_cast<size_t>(kSampleAssetIslandCount));

        const auto islands = sampleAssetIslands();
        for (int i = 0; i < kSampleAssetIslandCount; ++i) {
            const UvRect& r = islands[static_cast<size_t>(i)];
            EXPECT_EQ(asset.islands[static_cast<size_t>(i)].u0, r.u0);
            EXPECT_EQ(asset.islands[static_cast<size_t>(i)].v1, r.v1);
            EXPECT_GE(r.u0, kSampleAssetPaddingUv * 0.999);
            EXPECT_LE(r.u1, 1 - kSampleAssetPaddingUv * 0.999);
            EXPECT_GE(r.v0, kSampleAssetPaddingUv * 0.999);
            EXPECT_LE(r.v1, 1 - kSampleAssetPaddingUv * 0.999);
            for (int j = 0; j < i; ++j) {  // at least two paddings apart
                const UvRect& s = islands[static_cast<size_t>(j)];
                const double gapU = std::max(s.u0 - r.u1, r.u0 - s.u1), gapV = std::max(s.v0 - r.v1, r.v0 - s.v1);
                EXPECT_GE(std::max(gapU, gapV), 2 * kSampleAssetPaddingUv * 0.999) << i << " vs " << j;
            }
        }
        // Every UV component lies in one island, and each island holds exactly one component.
        std::map<uint32_t, std::set<int>> islandsOfComponent;
        for (const auto& t : m.triangles) {
            std::array<double, 2> c{0, 0};
            for (uint32_t i : t) {
                c[0] += m.uvs[i][0] / 3.0;
                c[1] += m.uvs[i][1] / 3.0;
            }
            const int island = sampleAssetIslandAt(c);
            ASSERT_GE(island, 0);
            islandsOfComponent[uv.find(t[0])].insert(island);
        }
        std::set<int> seen;
        for (const auto& [root, set] : islandsOfComponent) {
            ASSERT_EQ(set.size(), 1u);
            EXPECT_TRUE(seen.insert(*set.begin()).second);
        }
    }
}

TEST(SampleAsset, UvTrianglesDoNotOverlap) {
    for (const SampleAssetOptions& o : {SampleAssetOptions{1024, 8}, SampleAssetOptions{64, 1}}) {
        SCOPED_TRACE(describe(o));
        const SampleAsset asset = make(o);
        const TriangleMesh& m = asset.mesh;
        // Count, at a grid of sample points, the triangles strictly containing each point.
        const int n = 1536;
        std::vector<uint8_t> covered(static_cast<size_t>(n) * n, 0);
        double uvArea = 0;
        for (const auto& t : m.triangles) {
            const auto &a = m.uvs[t[0]], &b = m.uvs[t[1]], &c = m.uvs[t[2]];
            const double area = uvSignedArea(m, t);
            uvArea += std::abs(area);
            const double s = area > 0 ? 1.0 : -1.0;
            const double umin = std::min({a[0], b[0], c[0]}), umax = std::max({a[0], b[0], c[0]});
            const double vmin = std::min({a[1], b[1], c[1]}), vmax = std::max({a[1], b[1], c[1]});
            const int x0 = std::max(0, int(std::floor(umin * n - 0.5))), x1 = std::min(n - 1, int(std::ceil(umax * n)));
            const int y0 = std::max(0, int(std::floor(vmin * n - 0.5))), y1 = std::min(n - 1, int(std::ceil(vmax * n)));
            auto edge = [](const std::array<float, 2>& p, const std::array<float, 2>& q, double u, double v) {
                return (double(q[0]) - p[0]) * (v - p[1]) - (double(q[1]) - p[1]) * (u - p[0]);
            };
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const double u = (x + 0.5) / n, v = (y + 0.5) / n;
                    if (s * edge(a, b, u, v) > 0 && s * edge(b, c, u, v) > 0 && s * edge(c, a, u, v) > 0) {
                        uint8_t& k = covered[static_cast<size_t>(y) * n + static_cast<size_t>(x)];
                        ASSERT_EQ(k, 0) << "UV triangles overlap at (" << u << ", " << v << ")";
                        ++k;
                    }
                }
        }
        // The triangles tile the island rectangles exactly.
        double rects = 0;
        for (const UvRect& r : asset.islands) rects += (r.u1 - r.u0) * (r.v1 - r.v0);
        EXPECT_NEAR(uvArea, rects, 1e-5);
        const double hits = static_cast<double>(std::count(covered.begin(), covered.end(), 1));
        EXPECT_NEAR(hits / (double(n) * n), rects, 0.01);
    }
}

TEST(SampleAsset, TexelsHoldTheProceduralColourOfTheirSurfacePoint) {
    for (const SampleAssetOptions& o : {SampleAssetOptions{1024, 8}, SampleAssetOptions{64, 1}}) {
        SCOPED_TRACE(describe(o));
        const SampleAsset asset = make(o);
        const Image& img = asset.baseColor;
        ASSERT_EQ(img.width, o.textureSize);
        ASSERT_EQ(img.height, o.textureSize);
        ASSERT_EQ(img.channels, 3);
        ASSERT_TRUE(validateImage(img).isOk());
        const int size = o.textureSize, gutter = sampleAssetGutterTexels(size);
        size_t inIsland = 0, inGutter = 0, background = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const std::array<double, 2> uv{(x + 0.5) / size, (y + 0.5) / size};
                const uint8_t* px = img.texel(x, y);
                const std::optional<Vec3> p = sampleAssetSurfacePoint(uv, o);
                if (!p) {
                    ASSERT_TRUE(px[0] == 0 && px[1] == 0 && px[2] == 0) << "background texel " << x << "," << y;
                    ++background;
                    continue;
                }
                const std::array<uint8_t, 3> want = sampleAssetColor8(*p);
                ASSERT_TRUE(px[0] == want[0] && px[1] == want[1] && px[2] == want[2]) << "texel " << x << "," << y;
                ASSERT_TRUE(px[0] > 0 || px[1] > 0 || px[2] > 0) << "black texel " << x << "," << y;
                EXPECT_EQ(sampleAssetTexel(asset, uv), want);
                if (sampleAssetIslandAt(uv) >= 0) {
                    ++inIsland;
                } else {
                    ++inGutter;
                    // Filled gutter texels are within `gutter` texels of an island.
                    bool near = false;
                    for (const UvRect& r : asset.islands)
                        near |= uv[0] > r.u0 - (gutter + 0.01) / size && uv[0] < r.u1 + (gutter + 0.01) / size &&
                                uv[1] > r.v0 - (gutter + 0.01) / size && uv[1] < r.v1 + (gutter + 0.01) / size;
                    ASSERT_TRUE(near) << "texel " << x << "," << y;
                }
            }
        EXPECT_GT(inIsland, size_t(size) * size / 2);
        EXPECT_GT(inGutter, 0u);
        EXPECT_GT(background, 0u);
        // A surface point's colour is continuous across a seam: the gutter texels just
        // outside an island continue the picture (no black at bilinear footprints).
        for (const UvRect& r : asset.islands) {
            const int x = static_cast<int>(std::ceil(r.u0 * size - 0.5)) - 1;  // the first column left of the edge
            const int y = static_cast<int>(std::floor((r.v0 + r.v1) / 2 * size));
            const uint8_t* px = img.texel(x, y);
            EXPECT_TRUE(px[0] > 0 || px[1] > 0 || px[2] > 0);
        }
    }
}

TEST(SampleAsset, TextureAtTriangleInteriorIsTheColourOfThatPoint) {
    const SampleAsset& asset = defaultAsset();
    const TriangleMesh& m = asset.mesh;
    const int size = asset.baseColor.width;
    // Model units per texel: island 0 (+y) spans the box's outer x extent.
    const double outerX = kSampleAssetInnerHalfExtents[0] + kSampleAssetRadius;
    const double unitsPerTexel = 2 * outerX / ((asset.islands[0].u1 - asset.islands[0].u0) * size);
    // Away from checker edges (by more than the nearest-texel offset and the
    // mesh's chordal error), the texel at a point's UV has that point's colour.
    const double margin = 2 * unitsPerTexel + 0.01;
    const double weights[][3] = {{1 / 3.0, 1 / 3.0, 1 / 3.0}, {0.6, 0.2, 0.2}, {0.2, 0.6, 0.2}, {0.2, 0.2, 0.6}};
    size_t checked = 0, total = 0;
    int worst = 0;
    for (const auto& t : m.triangles)
        for (const auto& wt : weights) {
            Vec3 p{0, 0, 0};
            std::array<double, 2> uv{0, 0};
            for (int k = 0; k < 3; ++k) {
                const uint32_t i = t[static_cast<size_t>(k)];
                for (size_t a = 0; a < 3; ++a) p[a] += wt[k] * m.positions[i][a];
                uv[0] += wt[k] * m.uvs[i][0];
                uv[1] += wt[k] * m.uvs[i][1];
            }
            ++total;
            bool nearEdge = false;
            for (double x : p) {
                const double q = (x + kSampleAssetCheckerOffset) / kSampleAssetCheckerSize;
                nearEdge |= std::abs(q - std::round(q)) * kSampleAssetCheckerSize < margin;
            }
            if (nearEdge) continue;
            ++checked;
            const std::array<uint8_t, 3> got = sampleAssetTexel(asset, uv), want = sampleAssetColor8(p);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(got[static_cast<size_t>(c)]) - int(want[static_cast<size_t>(c)])));
        }
    EXPECT_GT(checked, total / 2);
    EXPECT_LE(worst, 2) << "largest difference between the texel at a point's UV and the point's colour";
}

TEST(SampleAsset, MapHasSharpAndSmoothContent) {
    const Image& img = defaultAsset().baseColor;
    size_t sharp = 0, smooth = 0;
    std::set<uint32_t> colours;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x + 1 < img.width; ++x) {
            const uint8_t *a = img.texel(x, y), *b = img.texel(x + 1, y);
            colours.insert(uint32_t(a[0]) << 16 | uint32_t(a[1]) << 8 | a[2]);
            if ((a[0] | a[1] | a[2]) == 0 || (b[0] | b[1] | b[2]) == 0) continue;
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
            if (d >= 60)
                ++sharp;
            else if (d >= 1 && d <= 3)
                ++smooth;
        }
    EXPECT_GT(sharp, 1000u);    // checker edges
    EXPECT_GT(smooth, 10000u);  // gradients
    EXPECT_GT(colours.size(), 5000u);
}

TEST(SampleAsset, IsDeterministic) {
    for (const SampleAssetOptions& o : {SampleAssetOptions{1024, 8}, SampleAssetOptions{128, 3}}) {
        SCOPED_TRACE(describe(o));
        const SampleAsset a = make(o), b = make(o);
        auto sameBytes = [](const auto& x, const auto& y) {
            return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
        };
        EXPECT_TRUE(sameBytes(a.mesh.positions, b.mesh.positions));
        EXPECT_TRUE(sameBytes(a.mesh.normals, b.mesh.normals));
        EXPECT_TRUE(sameBytes(a.mesh.uvs, b.mesh.uvs));
        EXPECT_TRUE(sameBytes(a.mesh.triangles, b.mesh.triangles));
        EXPECT_TRUE(sameBytes(a.baseColor.pixels, b.baseColor.pixels));
    }
    // The UV layout does not depend on the options.
    const SampleAsset small = make({64, 2});
    for (size_t i = 0; i < small.islands.size(); ++i) {
        EXPECT_EQ(small.islands[i].u0, defaultAsset().islands[i].u0);
        EXPECT_EQ(small.islands[i].v0, defaultAsset().islands[i].v0);
    }
}

TEST(SampleAsset, SampleNearestWrapsLikeRepeat) {
    Image img(4, 2, 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) img.texel(x, y)[0] = static_cast<uint8_t>(10 * y + x);
    EXPECT_EQ(sampleNearest(img, {0.0, 0.0})[0], 0);
    EXPECT_EQ(sampleNearest(img, {0.99, 0.99})[0], 13);
    EXPECT_EQ(sampleNearest(img, {0.26, 0.6})[0], 11);
    EXPECT_EQ(sampleNearest(img, {1.01, 1.01})[0], 0);
    EXPECT_EQ(sampleNearest(img, {-0.01, -0.01})[0], 13);
    EXPECT_EQ(sampleNearest(img, {0.1, 0.1})[3], 0);  // past the image's channels
}

// ---------------------------------------------------------------------------

template <typename T>
std::vector<T> accessorData(const tinygltf::Model& model, int accessorIndex, size_t components) {
    const tinygltf::Accessor& acc = model.accessors.at(static_cast<size_t>(accessorIndex));
    const tinygltf::BufferView& view = model.bufferViews.at(static_cast<size_t>(acc.bufferView));
    const tinygltf::Buffer& buf = model.buffers.at(static_cast<size_t>(view.buffer));
    EXPECT_TRUE(view.byteStride == 0 || view.byteStride == sizeof(T));
    const size_t bytes = acc.count * components * sizeof(typename T::value_type);
    EXPECT_LE(view.byteOffset + acc.byteOffset + bytes, buf.data.size());
    std::vector<T> out(acc.count);
    std::memcpy(out.data(), buf.data.data() + view.byteOffset + acc.byteOffset, bytes);
    return out;
}

void expectRoundTrip(const SampleAsset& asset, const ScratchDir& dir, const std::string& stem) {
    const std::string gltf = dir.file(stem + ".gltf");
    ASSERT_TRUE(fs::exists(gltf));
    ASSERT_TRUE(fs::exists(dir.file(stem + ".bin")));
    ASSERT_TRUE(fs::exists(dir.file(stem + "_baseColor.png")));
    EXPECT_EQ(dir.entries(), (std::set<std::string>{stem + ".gltf", stem + ".bin", stem + "_baseColor.png"}))
        << "no temporary file may be left behind";

    tinygltf::TinyGLTF loader;
    loader.SetPreserveImageChannels(true);
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &err, &warn, gltf)) << err;
    EXPECT_TRUE(err.empty()) << err;
    EXPECT_TRUE(warn.empty()) << warn;
    EXPECT_EQ(model.asset.version, "2.0");

    ASSERT_EQ(model.scenes.size(), 1u);
    ASSERT_EQ(model.nodes.size(), 1u);
    EXPECT_EQ(model.nodes[0].mesh, 0);
    ASSERT_EQ(model.meshes.size(), 1u);
    ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
    const tinygltf::Primitive& prim = model.meshes[0].primitives[0];
    EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
    ASSERT_EQ(prim.attributes.count("POSITION"), 1u);
    ASSERT_EQ(prim.attributes.count("NORMAL"), 1u);
    ASSERT_EQ(prim.attributes.count("TEXCOORD_0"), 1u);
    const TriangleMesh& m = asset.mesh;

    const tinygltf::Accessor& pos = model.accessors.at(static_cast<size_t>(prim.attributes.at("POSITION")));
    EXPECT_EQ(pos.count, m.vertexCount());
    EXPECT_EQ(pos.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(pos.type, TINYGLTF_TYPE_VEC3);
    const Aabb box = m.bounds();
    ASSERT_EQ(pos.minValues.size(), 3u);
    ASSERT_EQ(pos.maxValues.size(), 3u);
    for (size_t a = 0; a < 3; ++a) {
        EXPECT_EQ(static_cast<float>(pos.minValues[a]), static_cast<float>(box.min[a]));
        EXPECT_EQ(static_cast<float>(pos.maxValues[a]), static_cast<float>(box.max[a]));
    }
    EXPECT_TRUE((accessorData<std::array<float, 3>>(model, prim.attributes.at("POSITION"), 3) == m.positions));
    EXPECT_TRUE((accessorData<std::array<float, 3>>(model, prim.attributes.at("NORMAL"), 3) == m.normals));
    EXPECT_TRUE((accessorData<std::array<float, 2>>(model, prim.attributes.at("TEXCOORD_0"), 2) == m.uvs));
    const tinygltf::Accessor& idx = model.accessors.at(static_cast<size_t>(prim.indices));
    EXPECT_EQ(idx.count, 3 * m.triangleCount());
    EXPECT_EQ(idx.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    std::vector<std::array<uint32_t, 1>> flat = accessorData<std::array<uint32_t, 1>>(model, prim.indices, 1);
    ASSERT_EQ(flat.size(), 3 * m.triangleCount());
    for (size_t t = 0; t < m.triangleCount(); ++t)
        for (size_t k = 0; k < 3; ++k) ASSERT_EQ(flat[3 * t + k][0], m.triangles[t][k]);

    ASSERT_EQ(model.materials.size(), 1u);
    EXPECT_EQ(prim.material, 0);
    const auto& pbr = model.materials[0].pbrMetallicRoughness;
    EXPECT_EQ(pbr.baseColorTexture.index, 0);
    EXPECT_EQ(pbr.baseColorTexture.texCoord, 0);
    EXPECT_EQ(pbr.metallicFactor, 0.0);
    ASSERT_EQ(model.textures.size(), 1u);
    EXPECT_EQ(model.textures[0].source, 0);
    ASSERT_EQ(model.samplers.size(), 1u);
    EXPECT_EQ(model.textures[0].sampler, 0);
    EXPECT_EQ(model.samplers[0].magFilter, TINYGLTF_TEXTURE_FILTER_LINEAR);
    EXPECT_EQ(model.samplers[0].minFilter, TINYGLTF_TEXTURE_FILTER_LINEAR);
    EXPECT_EQ(model.samplers[0].wrapS, TINYGLTF_TEXTURE_WRAP_REPEAT);
    EXPECT_EQ(model.samplers[0].wrapT, TINYGLTF_TEXTURE_WRAP_REPEAT);

    // tinygltf decodes the PNG itself (stb_image): the same pixels.
    ASSERT_EQ(model.images.size(), 1u);
    const tinygltf::Image& image = model.images[0];
    EXPECT_EQ(image.width, asset.baseColor.width);
    EXPECT_EQ(image.height, asset.baseColor.height);
    EXPECT_EQ(image.component, 3);
    EXPECT_EQ(image.bits, 8);
    EXPECT_TRUE(image.image == asset.baseColor.pixels);

    // And so does readImage.
    Result<Image> back = readImage(dir.file(stem + "_baseColor.png"));
    ASSERT_TRUE(back.isOk()) << back.status().message();
    EXPECT_EQ(back->width, asset.baseColor.width);
    EXPECT_EQ(back->height, asset.baseColor.height);
    EXPECT_EQ(back->channels, 3);
    EXPECT_TRUE(back->pixels == asset.baseColor.pixels);
}

TEST(GltfWrite, RoundTripsThroughTinyGltf) {
    ScratchDir dir;
    const SampleAsset& asset = defaultAsset();
    Status s = writeGltf(asset.mesh, asset.baseColor, dir.file("box.gltf"));
    ASSERT_TRUE(s.isOk()) << s.message();
    expectRoundTrip(asset, dir, "box");

    // The image's URI and the buffer's are the plain file names.
    std::ifstream in(dir.file("box.gltf"));
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(json.find("\"box_baseColor.png\""), std::string::npos);
    EXPECT_NE(json.find("\"box.bin\""), std::string::npos);

    // Writing again replaces the files, byte for byte the same.
    std::ifstream bin1(dir.file("box.bin"), std::ios::binary);
    const std::string before((std::istreambuf_iterator<char>(bin1)), std::istreambuf_iterator<char>());
    ASSERT_TRUE(writeGltf(asset.mesh, asset.baseColor, dir.file("box.gltf")).isOk());
    std::ifstream bin2(dir.file("box.bin"), std::ios::binary);
    const std::string after((std::istreambuf_iterator<char>(bin2)), std::istreambuf_iterator<char>());
    EXPECT_EQ(before, after);
    std::ifstream in2(dir.file("box.gltf"));
    const std::string json2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
    EXPECT_EQ(json, json2);
}

TEST(GltfWrite, PercentEncodesUrisOfNamesThatNeedIt) {
    ScratchDir dir;
    const SampleAsset asset = make({64, 2});
    ASSERT_TRUE(writeGltf(asset.mesh, asset.baseColor, dir.file("my box+1.gltf")).isOk());
    std::ifstream in(dir.file("my box+1.gltf"));
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(json.find("\"my%20box%2B1.bin\""), std::string::npos);
    EXPECT_NE(json.find("\"my%20box%2B1_baseColor.png\""), std::string::npos);
    expectRoundTrip(asset, dir, "my box+1");
}

TEST(GltfWrite, ReportsErrors) {
    ScratchDir dir;
    const SampleAsset asset = make({64, 1});
    Status s = writeGltf(asset.mesh, asset.baseColor, dir.file("missing/box.gltf"));
    EXPECT_EQ(s.code(), Errc::Io) << s.message();
    EXPECT_TRUE(dir.entries().empty());

    EXPECT_EQ(writeGltf(asset.mesh, asset.baseColor, "").code(), Errc::InvalidArgument);
    EXPECT_EQ(writeGltf(asset.mesh, asset.baseColor, dir.path + "/").code(), Errc::InvalidArgument);
    TriangleMesh noUvs = asset.mesh;
    noUvs.uvs.clear();
    EXPECT_EQ(writeGltf(noUvs, asset.baseColor, dir.file("a.gltf")).code(), Errc::InvalidArgument);
    TriangleMesh badIndex = asset.mesh;
    badIndex.triangles[0][1] = static_cast<uint32_t>(badIndex.positions.size());
    EXPECT_EQ(writeGltf(badIndex, asset.baseColor, dir.file("a.gltf")).code(), Errc::InvalidArgument);
    Image badImage = asset.baseColor;
    badImage.pixels.pop_back();
    EXPECT_EQ(writeGltf(asset.mesh, badImage, dir.file("a.gltf")).code(), Errc::InvalidArgument);
    EXPECT_TRUE(dir.entries().empty());

    // A mesh without normals is written without NORMAL.
    TriangleMesh noNormals = asset.mesh;
    noNormals.normals.clear();
    ASSERT_TRUE(writeGltf(noNormals, asset.baseColor, dir.file("plain.gltf")).isOk());
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &err, &warn, dir.file("plain.gltf"))) << err;
    EXPECT_EQ(model.meshes.at(0).primitives.at(0).attributes.count("NORMAL"), 0u);
}

// ---------------------------------------------------------------------------

TEST(ImageIo, RoundTripsPixelsExactly) {
    ScratchDir dir;
    for (int channels = 1; channels <= 4; ++channels) {
        SCOPED_TRACE(channels);
        Image img(37, 19, channels);
        for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = static_cast<uint8_t>((i * 37 + i / 7) & 255);
        const std::string path = dir.file("img" + std::to_string(channels) + ".png");
        Status s = writeImage(img, path);
        ASSERT_TRUE(s.isOk()) << s.message();
        Result<Image> back = readImage(path);
        ASSERT_TRUE(back.isOk()) << back.status().message();
        EXPECT_EQ(back->width, img.width);
        EXPECT_EQ(back->height, img.height);
        EXPECT_EQ(back->channels, channels);
        EXPECT_TRUE(back->pixels == img.pixels) << "pixels (straight alpha included) must come back untouched";
    }
    EXPECT_EQ(dir.entries().size(), 4u) << "no temporary file may be left behind";

    // Same image, same bytes.
    Image img(16, 16, 3);
    img.pixels.assign(img.pixels.size(), 99);
    ASSERT_TRUE(writeImage(img, dir.file("a.png")).isOk());
    ASSERT_TRUE(writeImage(img, dir.file("b.png")).isOk());
    std::ifstream a(dir.file("a.png"), std::ios::binary), b(dir.file("b.png"), std::ios::binary);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>()),
              std::string((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>()));
}

TEST(ImageIo, ReportsErrors) {
    ScratchDir dir;
    Result<Image> missing = readImage(dir.file("missing.png"));
    ASSERT_FALSE(missing.isOk());
    EXPECT_EQ(missing.status().code(), Errc::Io);
    EXPECT_NE(missing.status().message().find("missing.png"), std::string::npos);

    {
        std::ofstream junk(dir.file("junk.png"), std::ios::binary);
        junk << "this is not a PNG file at all";
    }
    Result<Image> junk = readImage(dir.file("junk.png"));
    ASSERT_FALSE(junk.isOk());
    EXPECT_EQ(junk.status().code(), Errc::InvalidData) << junk.status().message();

    Image img(4, 4, 3);
    EXPECT_EQ(writeImage(img, dir.file("nowhere/x.png")).code(), Errc::Io);
    EXPECT_EQ(writeImage(img, dir.file("x.unknownformat")).code(), Errc::InvalidArgument);
    Image bad(4, 4, 3);
    bad.channels = 5;
    EXPECT_EQ(writeImage(bad, dir.file("y.png")).code(), Errc::InvalidArgument);
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"junk.png"}));
}

}  // namespace
