// Generated UV-mapped jobs for the tests of what uv2oct does to a bake's values
// (uv_fit_test.cpp, interpolate_averages_test.cpp): maps, meshes, their bake
// inputs, and the error of a texture's look-up against its map on the surface.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "octex/lookup.h"
#include "octex/sample_asset.h"
#include "octex/surface_sampling.h"
#include "octex/tree_edit.h"
#include "octex/uv_bake.h"

namespace octex::uvtest {

// A map of `squares`×`squares` black and white squares, rotated by a few
// degrees in UV so that no edge lies along a cell.
inline TextureMap checker(int size, int squares) {
    TextureMap m;
    m.width = m.height = size;
    m.texels.resize(size_t(size) * size_t(size) * 4);
    const double c = std::cos(0.1), s = std::sin(0.1);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double u = (x + 0.5) / size, v = (y + 0.5) / size;
            const double ru = c * u - s * v, rv = s * u + c * v;
            const bool white = (int(std::floor(ru * squares)) + int(std::floor(rv * squares))) % 2 == 0;
            float* t = &m.texels[(size_t(y) * size_t(size) + size_t(x)) * 4];
            t[0] = white ? 0.9f : 0.05f;
            t[1] = white ? 0.8f : 0.1f;
            t[2] = white ? 0.2f : 0.6f;
            t[3] = 1.0f;
        }
    return m;
}

inline TextureMap fromImage(const Image& image) {
    TextureMap m;
    m.width = image.width, m.height = image.height;
    m.texels.resize(size_t(m.width) * size_t(m.height) * 4);
    for (size_t p = 0; p < size_t(m.width) * size_t(m.height); ++p) {
        for (int c = 0; c < 3; ++c)
            m.texels[4 * p + size_t(c)] = srgbToLinear(image.pixels[p * size_t(image.channels) + size_t(c)] / 255.0f);
        m.texels[4 * p + 3] = 1.0f;
    }
    return m;
}

// One mesh, one map, RGB sRGB u8, at `depth` (0: matching the texels).
struct Job {
    TriangleMesh mesh;
    TextureMap map;
    BakeInput input;
    Job(TriangleMesh m, TextureMap t, int depth) : mesh(std::move(m)), map(std::move(t)) {
        BakeMaterial material;
        material.map = &map;
        input.materials.push_back(material);
        input.primitives.push_back({&mesh, &mesh.uvs, {}, 0});
        input.layout = ChannelLayout{};
        input.layout.space = ColorSpace::Srgb;
        const Aabb box = mesh.bounds();
        double extent = 0.0;
        for (int a = 0; a < 3; ++a) extent = std::max(extent, box.max[size_t(a)] - box.min[size_t(a)]);
        input.depth = depth > 0 ? depth : depthMatchingTexels(medianTexelSize(input), extent);
        input.root = RootCube::around(box.min, box.max, input.depth);
    }
};

inline TriangleMesh quad() {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0.2f}, {1, 1, 0.3f}, {0, 1, 0.1f}};  // a little tilted
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return m;
}

// Mean squared error, over the RGB channels in the stored sRGB encoding scaled
// to [0,1] (the units of a render's PSNR), of the Smooth look-up of `tree`
// against `map` (through each mesh's UVs) at `count` random points of the
// meshes' surfaces (seed `seed`).
inline double surfaceLookupError(const Octree& tree, const std::vector<const TriangleMesh*>& meshes,
                                 const TextureMap& map, size_t count, uint64_t seed) {
    const std::vector<SurfacePoint> points = sampleSurfaces(meshes, count, seed);
    const OctreeAccess access(tree);
    Sampler sampler(access);
    double sum = 0.0;
    size_t n = 0;
    for (const SurfacePoint& p : points) {
        const TriangleMesh& mesh = *meshes[p.mesh];
        const auto& t = mesh.triangles[p.triangle];
        double u = 0.0, v = 0.0;
        for (int c = 0; c < 3; ++c) {
            u += p.weights[size_t(c)] * double(mesh.uvs[t[size_t(c)]][0]);
            v += p.weights[size_t(c)] * double(mesh.uvs[t[size_t(c)]][1]);
        }
        float want[4], got[4];
        map.sampleBilinear(u, v, WrapMode::Repeat, WrapMode::Repeat, want);
        EXPECT_TRUE(sampler.sample(p.position, Filter::Smooth, got).isOk());
        if (std::isnan(got[0])) continue;
        for (int c = 0; c < 3; ++c) {
            const double e = double(linearToSrgb(std::clamp(got[c], 0.0f, 1.0f))) -
                             double(linearToSrgb(std::clamp(want[c], 0.0f, 1.0f)));
            sum += e * e;
        }
        n += 3;
    }
    return n ? sum / double(n) : 0.0;
}

// surfaceLookupError of a Job's mesh and map.
inline double lookupError(const Octree& tree, const Job& job, size_t count = 20000) {
    return surfaceLookupError(tree, {&job.mesh}, job.map, count, 7);
}

inline double psnr(double mse) { return 10.0 * std::log10(1.0 / mse); }

inline std::vector<CellCoord> cellsOf(const Octree& tree) {
    std::vector<CellCoord> cells;
    for (const LeafSample& l : collectLeaves(tree)) cells.push_back(l.cell);
    return cells;
}

// A checker quad and, against its edge, a small quad showing the whole map again: its
// texels are about 3 levels finer, so local depths bake it deeper, with held
// values where the depths meet.
struct LocalJob {
    TriangleMesh body, feature;
    TextureMap map;
    BakeInput input;
    LocalJob() : map(checker(256, 6)) {
        body.positions = {{0, 0, 0.5f}, {1, 0, 0.5f}, {1, 0.8f, 0.5f}, {0, 0.8f, 0.5f}};
        body.triangles = {{0, 1, 2}, {0, 2, 3}};
        body.uvs = {{0, 0}, {0.25f, 0}, {0.25f, 0.25f}, {0, 0.25f}};
        feature.positions = {{0.4f, 0.8f, 0.5f}, {0.52f, 0.8f, 0.5f}, {0.52f, 0.92f, 0.5f}, {0.4f, 0.92f, 0.5f}};
        feature.triangles = {{0, 1, 2}, {0, 2, 3}};
        feature.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        BakeMaterial material;
        material.map = &map;
        input.materials.push_back(material);
        input.primitives.push_back({&body, &body.uvs, {}, 0});
        input.primitives.push_back({&feature, &feature.uvs, {}, 0});
        input.primitives.back().surface = 1;
        input.layout = ChannelLayout{};
        input.layout.space = ColorSpace::Srgb;
        input.depth = depthMatchingTexels(medianTexelSize(input), 1.0);
        input.root = RootCube::around({0.0, 0.0, 0.5}, {1.0, 0.92, 0.5}, input.depth);
        input.localDepthLimit = input.depth + 4;
    }
};

// surfaceLookupError over both quads.
inline double localError(const Octree& tree, const LocalJob& job) {
    return surfaceLookupError(tree, {&job.body, &job.feature}, job.map, 40000, 9);
}

}  // namespace octex::uvtest
