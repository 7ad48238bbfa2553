// bakeUvMaps: triangles with UV-mapped materials → rasterizer input and colour source.
#include "octex/uv_bake.h"

#include <algorithm>
#include <cmath>

#include "bake_triangles.h"
#include "octex/vec3.h"

namespace octex {

namespace {

Vec3d corner(const TriangleMesh& m, uint32_t vertex) { return toDouble(m.positions[vertex]); }

std::array<double, 2> uvOf(const BakePrimitive& p, uint32_t vertex) {
    const auto& uv = (*p.uvs)[vertex];
    return p.uvTransform.apply({uv[0], uv[1]});
}

// The edge of a texel of the triangle's map on its surface,
// sqrt(area / (UV area · width · height)); 0 without a map or UV area.
double triangleTexelSize(const BakeInput& input, const BakePrimitive& p, const std::array<uint32_t, 3>& t) {
    const TextureMap* map = input.materials[size_t(p.material)].map;
    if (!map || !p.uvs) return 0.0;
    const double area = triangleArea(corner(*p.mesh, t[0]), corner(*p.mesh, t[1]), corner(*p.mesh, t[2]));
    const auto a = uvOf(p, t[0]), b = uvOf(p, t[1]), c = uvOf(p, t[2]);
    const double uvArea = 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    const double texels = uvArea * map->width * map->height;
    if (!(area > 0.0) || !(texels > 0.0) || !std::isfinite(area / texels)) return 0.0;
    return std::sqrt(area / texels);
}

// The tree's depth for these triangle depths (none: every triangle at `depth`).
int deepestOf(int depth, const std::vector<uint8_t>& depths) {
    return depths.empty() ? depth : std::max(depth, int(*std::max_element(depths.begin(), depths.end())));
}

}  // namespace

double medianTexelSize(const BakeInput& input) {
    std::vector<std::pair<double, double>> sizeAndWeight;
    for (const BakePrimitive& p : input.primitives)
        for (const auto& t : p.mesh->triangles)
            if (const double size = triangleTexelSize(input, p, t); size > 0.0)
                sizeAndWeight.emplace_back(size, triangleArea(corner(*p.mesh, t[0]), corner(*p.mesh, t[1]),
                                                              corner(*p.mesh, t[2])));
    if (sizeAndWeight.empty()) return 0.0;
    std::sort(sizeAndWeight.begin(), sizeAndWeight.end());
    double total = 0.0;
    for (const auto& s : sizeAndWeight) total += s.second;
    double running = 0.0;
    for (const auto& s : sizeAndWeight) {
        running += s.second;
        if (running >= 0.5 * total) return s.first;
    }
    return sizeAndWeight.back().first;
}

std::vector<uint8_t> triangleDepths(const BakeInput& input) {
    if (input.localDepthLimit <= input.depth) return {};
    std::vector<uint8_t> depths;
    for (const BakePrimitive& p : input.primitives)
        for (const auto& t : p.mesh->triangles) {
            const double size = triangleTexelSize(input, p, t);
            const int matched = size > 0.0 ? int(std::floor(std::log2(input.root.edge / size) + 0.5)) : input.depth;
            depths.push_back(uint8_t(std::clamp(matched, input.depth, std::min(input.localDepthLimit, kMaxDepth))));
        }
    return depths;
}

int deepestDepth(const BakeInput& input) { return deepestOf(input.depth, triangleDepths(input)); }

double estimateLeaves(const BakeInput& input) {
    const std::vector<uint8_t> depths = triangleDepths(input);
    double leaves = 0.0;
    size_t index = 0;
    for (const BakePrimitive& p : input.primitives) {
        for (const auto& t : p.mesh->triangles) {
            const Vec3d a = corner(*p.mesh, t[0]);
            const Vec3d n =
                cross(sub(corner(*p.mesh, t[1]), a), sub(corner(*p.mesh, t[2]), a));  // 2 · area · unit normal
            // Σ (|nx| + |ny| + |nz|) · area / cell²
            const double crossings = 0.5 * (std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]));
            const double cell = input.root.cellEdge(depths.empty() ? input.depth : depths[index]);
            ++index;
            if (std::isfinite(crossings)) leaves += crossings / (cell * cell);
        }
    }
    return leaves;
}

int depthMatchingTexels(double texelSize, double extent) {
    if (!(texelSize > 0.0) || !(extent > 0.0)) return 1;
    // The root edge depends on the depth through its margin: settle the two together.
    int depth = 1;
    for (int round = 0; round < 4; ++round) {
        const double edge = RootCube::around({0, 0, 0}, {extent, extent, extent}, depth).edge;
        depth = std::clamp(int(std::floor(std::log2(edge / texelSize) + 0.5)), 1, kMaxDepth);
    }
    return depth;
}

namespace detail {

void MaterialColorSource::sample(const SurfaceSample* samples, size_t count, float* out) const {
    for (size_t i = 0; i < count; ++i) {
        const BakeMaterial& m = m_materials[m_triangleMaterial[samples[i].triangle]];
        float texel[4] = {1, 1, 1, 1};
        if (m.map) m.map->sampleBilinear(samples[i].uv[0], samples[i].uv[1], m.wrapS, m.wrapT, texel);
        for (int c = 0; c < 4; ++c) out[4 * i + size_t(c)] = m.offset[size_t(c)] + m.scale[size_t(c)] * texel[c];
    }
}

Result<BakeTriangles> bakeTriangles(const BakeInput& input) {
    BakeTriangles out;
    for (size_t pi = 0; pi < input.primitives.size(); ++pi) {
        const BakePrimitive& p = input.primitives[pi];
        if (!p.mesh || p.material < 0 || size_t(p.material) >= input.materials.size())
            return invalidArgument("primitive " + std::to_string(pi) + ": no mesh or material out of range");
        const TextureMap* map = input.materials[size_t(p.material)].map;
        if (map && (!p.uvs || p.uvs->size() != p.mesh->positions.size()))
            return invalidArgument("primitive " + std::to_string(pi) + ": its map needs one UV per vertex");
        if (map) out.finestMap = std::max({out.finestMap, map->width, map->height});
        for (const auto& t : p.mesh->triangles) {
            out.triangles.push_back({corner(*p.mesh, t[0]), corner(*p.mesh, t[1]), corner(*p.mesh, t[2])});
            out.cornerUvs.push_back(map ? std::array<std::array<double, 2>, 3>{uvOf(p, t[0]), uvOf(p, t[1]),
                                                                               uvOf(p, t[2])}
                                        : std::array<std::array<double, 2>, 3>{});
            out.material.push_back(uint32_t(p.material));
            out.surfaces.push_back(p.surface);
        }
    }
    return out;
}

}  // namespace detail

Result<Octree> bakeUvMaps(const BakeInput& input, RasterReport* report,
                          std::function<void(uint64_t done, uint64_t total)> progress) {
    OCTEX_ASSIGN_OR_RETURN(detail::BakeTriangles flat, detail::bakeTriangles(input));
    RasterInput raster;
    raster.layout = input.layout;
    raster.root = input.root;
    raster.triangleDepths = triangleDepths(input);
    raster.depth = deepestOf(input.depth, raster.triangleDepths);
    raster.triangles = std::move(flat.triangles);
    raster.cornerUvs = std::move(flat.cornerUvs);
    raster.surfaces = std::move(flat.surfaces);
    const detail::MaterialColorSource color(input.materials, flat.material);
    raster.color = &color;
    RasterOptions options;
    options.conflictTolerance = input.conflictTolerance;
    if (flat.finestMap > 0) options.uvSpacing = 0.5 / flat.finestMap;
    options.progress = std::move(progress);
    return rasterizeSurface(raster, options, report);
}

}  // namespace octex
