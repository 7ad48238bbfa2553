// uv2oct's baker (lib/uv_bake.cpp + formats/gltf/gltf_bake.cpp) against the
// source maps: at surface points, the octree's cell value must be the map's
// colour at the point's UV wherever the cell's averaging explains it (the map
// nearly constant over the cell's UV footprint, no other triangle in the
// cell). Plus the texel-size / depth matching on a synthetic quad.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "octex/channels.h"
#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/gltf_write.h"
#include "octex/octree.h"
#include "octex/sample_asset.h"
#include "octex/texture_map.h"
#include "octex/triangle_box.h"
#include "octex/uv_bake.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace octex;
using octex::test_support::ScratchDir;
using V3 = std::array<double, 3>;
using V2 = std::array<double, 2>;

std::string assetPath(const std::string& name) {
    return std::string(OCTEX_SOURCE_DIR) + "/../shared/assets/" + name + "/" + name + ".gltf";
}

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

// A small deterministic generator (the same numbers on every platform).
struct Rng {
    uint64_t s;
    double next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return double(s >> 11) * (1.0 / 9007199254740992.0);
    }
};

WrapMode wrapFromGltf(int w) {
    if (w == kGltfWrapClampToEdge) return WrapMode::ClampToEdge;
    if (w == kGltfWrapMirroredRepeat) return WrapMode::MirroredRepeat;
    return WrapMode::Repeat;
}

// The stored encoding of a linear value, as a float in [0,1] (sRGB colour channels encoded).
float encoded(const ChannelLayout& layout, int c, float linear) {
    return layout.isSrgbChannel(c) ? linearToSrgb(std::clamp(linear, 0.0f, 1.0f)) : linear;
}

// How the source of one primitive is sampled, derived from the glTF material
// (not from the baker's BakeMaterial), except the decoded map itself.
struct Source {
    const TextureMap* map = nullptr;  // null: constant factor
    const std::vector<std::array<float, 2>>* uvs = nullptr;
    std::optional<GltfTextureTransform> transform;
    WrapMode wrapS = WrapMode::Repeat, wrapT = WrapMode::Repeat;
    std::array<float, 4> factor{{1, 1, 1, 1}};

    V2 uvAt(uint32_t vertex) const {
        const auto& t = (*uvs)[vertex];
        const V2 uv{t[0], t[1]};
        return transform ? transform->apply(uv) : uv;
    }
    void color(const V2& uv, float* rgba) const {
        float texel[4] = {1, 1, 1, 1};
        if (map) map->sampleBilinear(uv[0], uv[1], wrapS, wrapT, texel);
        for (int c = 0; c < 4; ++c) rgba[c] = factor[size_t(c)] * texel[c];
    }
};

struct CheckResult {
    int located = 0, notLeaf = 0, nearEdge = 0, shared = 0, notFlat = 0, eligible = 0, agree = 0;
    int darkAgree = 0;  // agreeing points whose map is dark (luma below one half, encoded)
    std::string firstDisagreement;
};

// Bakes `scene`'s map of `role` at `depth` and compares cells with the map at
// `points` random surface points (area-weighted over the textured triangles).
CheckResult checkAgainstMaps(GltfScene scene, GltfMapRole role, int depth, int points, bool includeUntextured = false) {
    CheckResult r;
    Result<std::unique_ptr<UvBakeJob>> jobR = prepareUvBake(scene, role, depth);
    EXPECT_TRUE(jobR.isOk()) << jobR.status().message();
    if (!jobR.isOk()) return r;
    const UvBakeJob& job = *jobR.value();
    Result<Octree> treeR = bakeUvMaps(job.input());
    EXPECT_TRUE(treeR.isOk()) << treeR.status().message();
    if (!treeR.isOk()) return r;
    const Octree& tree = treeR.value();
    EXPECT_EQ(tree.maxDepth(), depth);
    const ChannelLayout& layout = tree.layout();
    const RootCube& root = tree.root();
    const double cellEdge = root.cellEdge(depth);
    const double diagonal = cellEdge * std::sqrt(3.0);

    // Per primitive: its source, from the glTF material.
    std::vector<Source> sources(scene.primitives.size());
    for (size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const GltfPrimitive& p = scene.primitives[pi];
        Source& s = sources[pi];
        if (p.material < 0) continue;  // the default material: white
        const GltfMaterial& m = scene.materials[size_t(p.material)];
        if (role == GltfMapRole::BaseColor)
            for (int c = 0; c < 4; ++c) s.factor[size_t(c)] = float(m.baseColorFactor[size_t(c)]);
        else if (role == GltfMapRole::Emissive)
            s.factor = {float(m.emissiveFactor[0]), float(m.emissiveFactor[1]), float(m.emissiveFactor[2]), 1.0f};
        const GltfTextureRef* ref = m.map(role);
        if (!ref) continue;
        const int set = ref->uvSet();
        EXPECT_LT(size_t(set), p.uvSets.size());
        if (size_t(set) >= p.uvSets.size()) continue;
        s.uvs = &p.uvSets[size_t(set)];
        s.transform = ref->transform;
        s.wrapS = wrapFromGltf(ref->wrapS);
        s.wrapT = wrapFromGltf(ref->wrapT);
        // The decoded map: the one of job.maps the baker uses for this material.
        const TextureMap* used = job.input().materials[size_t(p.material)].map;
        for (const auto& d : job.maps)
            if (&d->map == used) s.map = used;
        EXPECT_NE(s.map, nullptr) << "material " << p.material << "'s map is not among job.maps";
    }

    // Every triangle of the scene, for the "no other triangle in the cell" test.
    struct Tri {
        V3 a, b, c, lo, hi;
        size_t prim;
        uint32_t index;
    };
    std::vector<Tri> tris;
    std::vector<double> cumulativeArea;
    std::vector<size_t> candidates;  // indices into tris with a source we sample
    double totalArea = 0.0;
    for (size_t pi = 0; pi < scene.primitives.size(); ++pi) {
        const TriangleMesh& mesh = scene.primitives[pi].mesh;
        for (uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
            Tri t;
            const auto corner = [&](int k) {
                const auto& q = mesh.positions[mesh.triangles[ti][size_t(k)]];
                return V3{q[0], q[1], q[2]};
            };
            t.a = corner(0), t.b = corner(1), t.c = corner(2);
            for (int k = 0; k < 3; ++k) {
                t.lo[size_t(k)] = std::min({t.a[size_t(k)], t.b[size_t(k)], t.c[size_t(k)]});
                t.hi[size_t(k)] = std::max({t.a[size_t(k)], t.b[size_t(k)], t.c[size_t(k)]});
            }
            t.prim = pi;
            t.index = ti;
            tris.push_back(t);
            const double area = 0.5 * norm(cross(sub(t.b, t.a), sub(t.c, t.a)));
            if ((sources[pi].map || includeUntextured) && std::isfinite(area) && area > 0.0) {
                totalArea += area;
                candidates.push_back(tris.size() - 1);
                cumulativeArea.push_back(totalArea);
            }
        }
    }
    EXPECT_GT(totalArea, 0.0);
    if (!(totalArea > 0.0)) return r;

    Rng rng{0x5eed0c7e};
    for (int n = 0; n < points; ++n) {
        const size_t pick =
            size_t(std::lower_bound(cumulativeArea.begin(), cumulativeArea.end(), rng.next() * totalArea) -
                   cumulativeArea.begin());
        const Tri& t = tris[candidates[std::min(pick, candidates.size() - 1)]];
        const Source& src = sources[t.prim];
        // A uniform interior point (barycentric).
        double s1 = rng.next(), s2 = rng.next();
        if (s1 + s2 > 1.0) s1 = 1.0 - s1, s2 = 1.0 - s2;
        const double w0 = 1.0 - s1 - s2, w1 = s1, w2 = s2;
        V3 p;
        for (size_t k = 0; k < 3; ++k) p[k] = w0 * t.a[k] + w1 * t.b[k] + w2 * t.c[k];
        // A triangle in an axis plane: the point exactly in it (a plane on a cell
        // boundary belongs to the cell above it, as Octree::locate finds cells).
        for (size_t k = 0; k < 3; ++k)
            if (t.a[k] == t.b[k] && t.b[k] == t.c[k]) p[k] = t.a[k];

        const auto loc = tree.locate(p, depth);
        if (!loc) {
            ++r.notLeaf;
            continue;
        }
        ++r.located;
        if (loc->kind != Octree::Location::Kind::Leaf || loc->cell.depth != depth) {
            ++r.notLeaf;
            continue;
        }

        // Farther than one cell diagonal from the triangle's edges.
        const V3 e[3] = {sub(t.b, t.a), sub(t.c, t.b), sub(t.a, t.c)};
        const V3 o[3] = {t.a, t.b, t.c};
        bool nearEdge = false;
        for (int k = 0; k < 3; ++k)
            if (norm(cross(e[k], sub(p, o[k]))) / norm(e[k]) <= diagonal) nearEdge = true;
        if (nearEdge) {
            ++r.nearEdge;
            continue;
        }

        // No other triangle in the cell.
        const V3 boxMin = root.cellMin(loc->cell);
        const V3 boxMax{boxMin[0] + cellEdge, boxMin[1] + cellEdge, boxMin[2] + cellEdge};
        bool shared = false;
        for (const Tri& u : tris) {
            if (&u == &t) continue;
            if (u.hi[0] < boxMin[0] || u.lo[0] > boxMax[0] || u.hi[1] < boxMin[1] || u.lo[1] > boxMax[1] ||
                u.hi[2] < boxMin[2] || u.lo[2] > boxMax[2])
                continue;
            if (triangleBoxOverlap(u.a, u.b, u.c, boxMin, boxMax)) {
                shared = true;
                break;
            }
        }
        if (shared) {
            ++r.shared;
            continue;
        }

        // The map over the cell's UV footprint: a disc of radius diagonal × the
        // triangle's largest UV stretch (UV length per world length).
        std::array<float, 4> lo{{1e30f, 1e30f, 1e30f, 1e30f}}, hi{{-1e30f, -1e30f, -1e30f, -1e30f}};
        const auto addSample = [&](const V2& uv) {
            float v[4];
            src.color(uv, v);
            for (int c = 0; c < layout.channels; ++c) {
                const float x = encoded(layout, c, v[c]);
                lo[size_t(c)] = std::min(lo[size_t(c)], x);
                hi[size_t(c)] = std::max(hi[size_t(c)], x);
            }
        };
        V2 uvP{0, 0};
        if (src.map) {
            const V2 ua = src.uvAt(scene.primitives[t.prim].mesh.triangles[t.index][0]);
            const V2 ub = src.uvAt(scene.primitives[t.prim].mesh.triangles[t.index][1]);
            const V2 uc = src.uvAt(scene.primitives[t.prim].mesh.triangles[t.index][2]);
            for (size_t k = 0; k < 2; ++k) uvP[k] = w0 * ua[k] + w1 * ub[k] + w2 * uc[k];
            // Local 2D frame of the triangle; J maps local lengths to UV lengths.
            const V3 e1 = sub(t.b, t.a), e2 = sub(t.c, t.a);
            const double l1 = norm(e1);
            const V3 x{e1[0] / l1, e1[1] / l1, e1[2] / l1};
            const double e2x = dot(e2, x);
            const double e2y = norm(sub(e2, {x[0] * e2x, x[1] * e2x, x[2] * e2x}));
            // [d1 d2] = J [[l1, e2x], [0, e2y]]  →  J = [d1 d2] · inverse.
            const double d1u = ub[0] - ua[0], d1v = ub[1] - ua[1], d2u = uc[0] - ua[0], d2v = uc[1] - ua[1];
            const double j00 = d1u / l1, j10 = d1v / l1;
            const double j01 = (d2u - j00 * e2x) / e2y, j11 = (d2v - j10 * e2x) / e2y;
            // Largest singular value of J.
            const double a2 = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;
            const double det = j00 * j11 - j01 * j10;
            const double sigma = std::sqrt(0.5 * (a2 + std::sqrt(std::max(0.0, a2 * a2 - 4 * det * det))));
            const double radius = diagonal * sigma;
            const double texel = 1.0 / std::max(src.map->width, src.map->height);
            const double step = std::max(radius / 20.0, 0.5 * texel);
            const int steps = int(std::ceil(radius / step));
            for (int iy = -steps; iy <= steps; ++iy)
                for (int ix = -steps; ix <= steps; ++ix) {
                    const double du = ix * step, dv = iy * step;
                    if (du * du + dv * dv > radius * radius) continue;
                    addSample({uvP[0] + du, uvP[1] + dv});
                }
        }
        addSample(uvP);
        bool flat = true;
        for (int c = 0; c < layout.channels; ++c)
            if (hi[size_t(c)] - lo[size_t(c)] > 3.0f / 255.0f) flat = false;
        if (!flat) {
            ++r.notFlat;
            continue;
        }

        ++r.eligible;
        float cell[4];
        decodeValue(layout, tree.leafValue(loc->node, loc->child), cell);
        bool ok = true;
        for (int c = 0; c < layout.channels; ++c) {
            const float x = encoded(layout, c, cell[c]);
            if (x < lo[size_t(c)] - 1.5f / 255.0f || x > hi[size_t(c)] + 1.5f / 255.0f) ok = false;
        }
        if (ok) {
            ++r.agree;
            if (layout.channels >= 3 && 0.2126f * hi[0] + 0.7152f * hi[1] + 0.0722f * hi[2] < 0.5f) ++r.darkAgree;
        } else if (r.firstDisagreement.empty()) {
            r.firstDisagreement = "primitive " + std::to_string(t.prim) + " triangle " + std::to_string(t.index) +
                                  " uv (" + std::to_string(uvP[0]) + ", " + std::to_string(uvP[1]) + "): cell";
            for (int c = 0; c < layout.channels; ++c)
                r.firstDisagreement += " " + std::to_string(encoded(layout, c, cell[c]) * 255.0f);
            r.firstDisagreement += ", map";
            for (int c = 0; c < layout.channels; ++c)
                r.firstDisagreement +=
                    " [" + std::to_string(lo[size_t(c)] * 255.0f) + ", " + std::to_string(hi[size_t(c)] * 255.0f) + "]";
        }
    }
    return r;
}

void expectAgreement(const CheckResult& r, int minEligible, double share = 0.98) {
    EXPECT_EQ(r.notLeaf, 0) << "surface points outside any leaf at the bake depth";
    EXPECT_GE(r.eligible, minEligible) << "too few points where the map is flat over the cell";
    EXPECT_GE(r.agree, int(std::ceil(share * r.eligible)))
        << r.agree << " of " << r.eligible << " agree; first disagreement: " << r.firstDisagreement;
    std::cout << "[ checked  ] " << r.eligible << " eligible of " << r.located << " points (" << r.nearEdge
              << " near an edge, " << r.shared << " sharing the cell, " << r.notFlat << " not flat), " << r.agree
              << " agree\n";
}

#define LOAD_OR_SKIP(var, name)                                                 \
    if (!fs::exists(assetPath(name))) GTEST_SKIP() << "no " << assetPath(name); \
    Result<GltfScene> var##_r = loadGltfScene(assetPath(name));                 \
    ASSERT_TRUE(var##_r.isOk()) << var##_r.status().message();                  \
    const GltfScene& var = var##_r.value()

TEST(UvBakeMaps, SampleAsset) {
    ScratchDir dir("uvbake");
    SampleAssetOptions options;
    options.textureSize = 512;
    options.tessellation = 1;  // large flat triangles: many points far from any edge
    Result<SampleAsset> asset = makeSampleAsset(options);
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    const std::string path = dir.file("sample.gltf");
    ASSERT_TRUE(writeGltf(asset.value().mesh, asset.value().baseColor, path).isOk());
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    expectAgreement(checkAgainstMaps(scene.value(), GltfMapRole::BaseColor, 8, 3000), 500);
}

TEST(UvBakeMaps, BoxTexturedRepeat) {
    LOAD_OR_SKIP(scene, "BoxTextured");
    // The box's UVs run beyond 1 (REPEAT).
    bool beyond = false;
    for (const auto& p : scene.primitives)
        for (const auto& uv : p.uvSets.at(0))
            if (uv[0] > 1.0f || uv[1] > 1.0f || uv[0] < 0.0f || uv[1] < 0.0f) beyond = true;
    EXPECT_TRUE(beyond) << "BoxTextured no longer has UVs outside [0, 1]";
    expectAgreement(checkAgainstMaps(scene, GltfMapRole::BaseColor, 7, 2000), 300);
}

TEST(UvBakeMaps, TextureTransformClamp) {
    LOAD_OR_SKIP(scene, "TextureTransformTest");
    int transformed = 0, clamped = 0;
    for (const auto& m : scene.materials)
        if (m.baseColor) {
            transformed += m.baseColor->transform.has_value();
            clamped += m.baseColor->wrapS == kGltfWrapClampToEdge;
        }
    EXPECT_GT(transformed, 0);
    EXPECT_GT(clamped, 0);
    expectAgreement(checkAgainstMaps(scene, GltfMapRole::BaseColor, 7, 3000), 300);
}

TEST(UvBakeMaps, MultiUvSecondSet) {
    LOAD_OR_SKIP(scene, "MultiUVTest");
    // Whichever role reads TEXCOORD_1.
    std::optional<GltfMapRole> role;
    for (GltfMapRole candidate :
         {GltfMapRole::BaseColor, GltfMapRole::Emissive, GltfMapRole::MetallicRoughness, GltfMapRole::Occlusion})
        for (const auto& m : scene.materials)
            if (const GltfTextureRef* ref = m.map(candidate); ref && ref->uvSet() == 1 && !role) role = candidate;
    ASSERT_TRUE(role.has_value()) << "no map on TEXCOORD_1";
    ASSERT_TRUE(*role == GltfMapRole::BaseColor || *role == GltfMapRole::Emissive) << toString(*role);
    expectAgreement(checkAgainstMaps(scene, *role, 7, 2000), 300);
    // And the map on set 0.
    expectAgreement(checkAgainstMaps(scene, GltfMapRole::BaseColor, 7, 2000), 300);
}

TEST(UvBakeMaps, TextureCoordinateOrigin) {
    LOAD_OR_SKIP(scene, "TextureCoordinateTest");
    // The map is mostly white and nearly symmetric top to bottom: its orientation
    // shows only in the labels and checkers near the corners, so this asks for
    // (almost) every point (a v flipped to the wrong origin leaves ~1.2% wrong).
    const CheckResult r = checkAgainstMaps(scene, GltfMapRole::BaseColor, 7, 3000, true);
    expectAgreement(r, 300, 0.995);
    EXPECT_GE(r.darkAgree, 30) << "too few dark points checked";
}

TEST(UvBakeMaps, NegativeScaleMirrored) {
    LOAD_OR_SKIP(scene, "NegativeScaleTest");
    expectAgreement(checkAgainstMaps(scene, GltfMapRole::BaseColor, 8, 3000), 300);
}

// A 1×1 quad in the xy plane with UVs over the whole map.
struct Quad {
    TriangleMesh mesh;
    std::vector<std::array<float, 2>> uvs;
    explicit Quad(float size, float uvSize = 1.0f) {
        mesh.positions = {{0, 0, 0}, {size, 0, 0}, {size, size, 0}, {0, size, 0}};
        mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
        uvs = {{0, 0}, {uvSize, 0}, {uvSize, uvSize}, {0, uvSize}};
    }
};

TextureMap grey(int w, int h) {
    TextureMap m;
    m.width = w, m.height = h;
    m.texels.assign(size_t(w) * size_t(h) * 4, 0.5f);
    return m;
}

TEST(UvBakeTexels, MedianTexelSizeOfQuad) {
    const Quad quad(1.0f);
    const TextureMap map = grey(256, 256);
    BakeInput in;
    BakeMaterial m;
    m.map = &map;
    in.materials.push_back(m);
    in.primitives.push_back({&quad.mesh, &quad.uvs, {}, 0});
    EXPECT_NEAR(medianTexelSize(in), 1.0 / 256.0, 1e-12);

    // A UV transform scaling by 1/2 halves the UV area: texels twice as big on the surface.
    BakeInput scaled = in;
    scaled.primitives[0].uvTransform.m = {0.5, 0, 0, 0, 0.5, 0};
    EXPECT_NEAR(medianTexelSize(scaled), 2.0 / 256.0, 1e-12);

    // Area-weighted median: a small quad with coarse texels does not move it.
    const Quad small(0.1f);
    const TextureMap coarse = grey(16, 16);
    BakeMaterial mc;
    mc.map = &coarse;
    in.materials.push_back(mc);
    in.primitives.push_back({&small.mesh, &small.uvs, {}, 1});
    EXPECT_NEAR(medianTexelSize(in), 1.0 / 256.0, 1e-12);

    // No map: 0.
    BakeInput none;
    none.materials.push_back(BakeMaterial{});
    none.primitives.push_back({&quad.mesh, nullptr, {}, 0});
    EXPECT_EQ(medianTexelSize(none), 0.0);
}

TEST(UvBakeTexels, DepthMatchingTexels) {
    // 1×1 quad, texel 1/256: the cell edge (root edge with its margin / 2^d) nearest 1/256.
    const int d = depthMatchingTexels(1.0 / 256.0, 1.0);
    EXPECT_EQ(d, 8);
    const double edge = RootCube::around({0, 0, 0}, {1, 1, 1}, d).cellEdge(d);
    EXPECT_LT(std::abs(std::log2(edge * 256.0)), 0.5) << edge;
    for (int other : {d - 1, d + 1}) {
        const double e = RootCube::around({0, 0, 0}, {1, 1, 1}, other).cellEdge(other);
        EXPECT_GT(std::abs(std::log2(e * 256.0)), std::abs(std::log2(edge * 256.0)));
    }
    EXPECT_EQ(depthMatchingTexels(1.0 / 1024.0, 1.0), 10);
    EXPECT_EQ(depthMatchingTexels(1.0 / 1024.0, 4.0), 12);

    // Ties go deeper: a texel at the log2 midpoint between depths 9 and 10.
    const double root10 = RootCube::around({0, 0, 0}, {1, 1, 1}, 10).edge;
    const double tie = root10 / std::exp2(9.5);
    EXPECT_EQ(depthMatchingTexels(tie * (1.0 - 1e-9), 1.0), 10);
    EXPECT_EQ(depthMatchingTexels(tie, 1.0), 10);
    EXPECT_EQ(depthMatchingTexels(tie * (1.0 + 1e-6), 1.0), 9);

    // Clamped, and 1 for no texels.
    EXPECT_EQ(depthMatchingTexels(1e-12, 1.0), kMaxDepth);
    EXPECT_EQ(depthMatchingTexels(10.0, 1.0), 1);
    EXPECT_EQ(depthMatchingTexels(0.0, 1.0), 1);
}

TEST(UvBakeTexels, PreparedJobMatchesTexels) {
    // Through prepareUvBake: the generated asset's matched depth is the one for its median texel.
    ScratchDir dir("uvbake");
    SampleAssetOptions options;
    options.textureSize = 256;
    Result<SampleAsset> asset = makeSampleAsset(options);
    ASSERT_TRUE(asset.isOk());
    const std::string path = dir.file("s.gltf");
    ASSERT_TRUE(writeGltf(asset.value().mesh, asset.value().baseColor, path).isOk());
    Result<GltfScene> scene = loadGltfScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    Result<std::unique_ptr<UvBakeJob>> job = prepareUvBake(scene.value(), GltfMapRole::BaseColor, 0);
    ASSERT_TRUE(job.isOk()) << job.status().message();
    const auto ext = scene.value().bounds.extent();
    EXPECT_GT(job.value()->texelSize, 0.0);
    EXPECT_EQ(job.value()->matchedDepth,
              depthMatchingTexels(job.value()->texelSize, std::max({ext[0], ext[1], ext[2]})));
    EXPECT_EQ(job.value()->input().depth, job.value()->matchedDepth);
    EXPECT_FALSE(prepareUvBake(scene.value(), GltfMapRole::BaseColor, kMaxDepth + 1).isOk());
    EXPECT_FALSE(prepareUvBake(scene.value(), GltfMapRole::Emissive, 6).isOk());  // no emissive map
}

}  // namespace
