// bakeUvMaps: triangles with UV-mapped materials → rasterizer input and colour source.
#include "octex/uv_bake.h"

#include <algorithm>
#include <cmath>

#include "bake_triangles.h"
#include "octex/normal_map.h"
#include "octex/vec3.h"

namespace octex {

namespace {

Vec3d corner(const TriangleMesh& m, uint32_t vertex) { return toDouble(m.positions[vertex]); }

std::array<double, 2> uvOf(const BakePrimitive& p, uint32_t vertex) {
    const auto& uv = (*p.uvs)[vertex];
    return p.uvTransform.apply({uv[0], uv[1]});
}

// The edge of a texel of the triangle's map on its surface,
// sqrt(area / (UV area · width · height)), as the depth rule counts it
// (2^-texelDepthOffset of it); 0 without a map or UV area.
double triangleTexelSize(const BakeInput& input, const BakePrimitive& p, const std::array<uint32_t, 3>& t) {
    const TextureMap* map = input.materials[size_t(p.material)].map;
    if (!map || !p.uvs) return 0.0;
    const double area = triangleArea(corner(*p.mesh, t[0]), corner(*p.mesh, t[1]), corner(*p.mesh, t[2]));
    const auto a = uvOf(p, t[0]), b = uvOf(p, t[1]), c = uvOf(p, t[2]);
    const double uvArea = 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    const double texels = uvArea * map->width * map->height;
    if (!(area > 0.0) || !(texels > 0.0) || !std::isfinite(area / texels)) return 0.0;
    return std::ldexp(std::sqrt(area / texels), -input.texelDepthOffset);
}

// The tree's depth for these triangle depths (none: every triangle at `depth`).
int deepestOf(int depth, const std::vector<uint8_t>& depths) {
    return depths.empty() ? depth : std::max(depth, int(*std::max_element(depths.begin(), depths.end())));
}

// Whether input `x` has the first input's primitives (the same meshes and surfaces).
bool sharesPrimitives(const std::vector<BakeInput>& inputs, size_t x) {
    const std::vector<BakePrimitive>& a = inputs[0].primitives;
    const std::vector<BakePrimitive>& b = inputs[x].primitives;
    if (a.size() != b.size()) return false;
    for (size_t p = 0; p < a.size(); ++p)
        if (a[p].mesh != b[p].mesh || a[p].surface != b[p].surface) return false;
    return true;
}

// Per triangle of the first input's primitives, in order, the finest texel
// edge of the maps of every input sharing them (0 where none has a map).
std::vector<double> finestTexelSizes(const std::vector<BakeInput>& inputs) {
    std::vector<double> sizes;
    if (inputs.empty()) return sizes;
    std::vector<size_t> sharing;
    for (size_t x = 0; x < inputs.size(); ++x)
        if (sharesPrimitives(inputs, x)) sharing.push_back(x);
    const std::vector<BakePrimitive>& primitives = inputs[0].primitives;
    for (size_t p = 0; p < primitives.size(); ++p)
        for (const auto& t : primitives[p].mesh->triangles) {
            double finest = 0.0;
            for (size_t x : sharing) {
                const double size = triangleTexelSize(inputs[x], inputs[x].primitives[p], t);
                if (size > 0.0 && (finest == 0.0 || size < finest)) finest = size;
            }
            sizes.push_back(finest);
        }
    return sizes;
}

}  // namespace

double medianTexelSize(const BakeInput& input) { return medianTexelSize(std::vector<BakeInput>{input}); }

double medianTexelSize(const std::vector<BakeInput>& inputs) {
    const std::vector<double> sizes = finestTexelSizes(inputs);
    std::vector<std::pair<double, double>> sizeAndWeight;
    size_t index = 0;
    if (!inputs.empty())
        for (const BakePrimitive& p : inputs[0].primitives)
            for (const auto& t : p.mesh->triangles)
                if (const double size = sizes[index++]; size > 0.0)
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

std::vector<uint8_t> triangleDepths(const BakeInput& input) { return triangleDepths(std::vector<BakeInput>{input}); }

std::vector<uint8_t> triangleDepths(const std::vector<BakeInput>& inputs) {
    if (inputs.empty() || inputs[0].localDepthLimit <= inputs[0].depth) return {};
    const BakeInput& input = inputs[0];
    std::vector<uint8_t> depths;
    for (const double size : finestTexelSizes(inputs)) {
        const int matched = size > 0.0 ? int(std::floor(std::log2(input.root.edge / size) + 0.5)) : input.depth;
        depths.push_back(uint8_t(std::clamp(matched, input.depth, std::min(input.localDepthLimit, kMaxDepth))));
    }
    return depths;
}

int deepestDepth(const BakeInput& input) { return deepestOf(input.depth, triangleDepths(input)); }

int deepestDepth(const std::vector<BakeInput>& inputs) {
    return inputs.empty() ? 0 : deepestOf(inputs[0].depth, triangleDepths(inputs));
}

double estimateLeaves(const BakeInput& input) { return estimateLeaves(std::vector<BakeInput>{input}); }

double estimateLeaves(const std::vector<BakeInput>& inputs) {
    if (inputs.empty()) return 0.0;
    const BakeInput& input = inputs[0];
    const std::vector<uint8_t> depths = triangleDepths(inputs);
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

namespace {

// b0·v0 + b1·v1 + b2·v2, in the rasterizer's order (SurfaceSample::uv).
template <size_t N>
std::array<double, N> interpolate(const std::array<double, 3>& b, const std::array<std::array<double, N>, 3>& v) {
    std::array<double, N> out;
    for (size_t a = 0; a < N; ++a) out[a] = b[0] * v[0][a] + b[1] * v[1][a] + b[2] * v[2][a];
    return out;
}

}  // namespace

MaterialColorSource::MaterialColorSource(std::vector<const BakeInput*> inputs,
                                         std::vector<const BakeTriangles*> triangles)
    : m_inputs(std::move(inputs)), m_triangles(std::move(triangles)) {}

void MaterialColorSource::sample(const SurfaceSample* samples, size_t count, float* out) const {
    const size_t textures = m_inputs.size();
    for (size_t i = 0; i < count; ++i) {
        const SurfaceSample& s = samples[i];
        for (size_t x = 0; x < textures; ++x) {
            const BakeInput& input = *m_inputs[x];
            const BakeTriangles& tris = *m_triangles[x];
            const BakeMaterial& m = input.materials[tris.material[s.triangle]];
            float texel[4] = {1, 1, 1, 1};
            if (m.map) {
                const std::array<double, 2> uv = interpolate(s.bary, tris.cornerUvs[s.triangle]);
                m.map->sampleBilinear(uv[0], uv[1], m.wrapS, m.wrapT, texel);
            }
            float* colour = out + 4 * (textures * i + x);
            for (int c = 0; c < 4; ++c) colour[c] = m.offset[size_t(c)] + m.scale[size_t(c)] * texel[c];
            if (input.normals) {
                const std::array<float, 3> n =
                    biasNormal(tangentToTextureNormal(colour, m.normalScale,
                                                      interpolate(s.bary, tris.cornerNormals[s.triangle]),
                                                      interpolate(s.bary, tris.cornerTangents[s.triangle])));
                colour[0] = n[0];
                colour[1] = n[1];
                colour[2] = n[2];
                colour[3] = 1.0f;
            }
        }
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
        const bool tangents = p.tangents && !p.tangents->empty();
        if (tangents && p.tangents->size() != p.mesh->positions.size())
            return invalidArgument("primitive " + std::to_string(pi) + ": not one tangent per vertex");
        const bool normals = !p.mesh->normals.empty();
        if (normals && p.mesh->normals.size() != p.mesh->positions.size())
            return invalidArgument("primitive " + std::to_string(pi) + ": not one normal per vertex");
        if (map) out.finestMap = std::max({out.finestMap, map->width, map->height});
        for (const auto& t : p.mesh->triangles) {
            out.triangles.push_back({corner(*p.mesh, t[0]), corner(*p.mesh, t[1]), corner(*p.mesh, t[2])});
            out.cornerUvs.push_back(map ? std::array<std::array<double, 2>, 3>{uvOf(p, t[0]), uvOf(p, t[1]),
                                                                               uvOf(p, t[2])}
                                        : std::array<std::array<double, 2>, 3>{});
            out.material.push_back(uint32_t(p.material));
            out.surfaces.push_back(p.surface);
            if (!input.normals) continue;
            const RasterTriangle& tri = out.triangles.back();
            const Vec3d face = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]));
            std::array<Vec3d, 3> n{face, face, face};
            std::array<std::array<double, 4>, 3> tangent{};
            for (int v = 0; v < 3; ++v) {
                if (normals) n[size_t(v)] = toDouble(p.mesh->normals[t[size_t(v)]]);
                if (tangents) {
                    const auto& tv = (*p.tangents)[t[size_t(v)]];
                    tangent[size_t(v)] = {tv[0], tv[1], tv[2], tv[3]};
                }
            }
            out.cornerNormals.push_back(n);
            out.cornerTangents.push_back(tangent);
        }
    }
    return out;
}

double longestUvEdge(const std::array<std::array<double, 2>, 3>& uv) {
    double longest = 0.0;
    for (int e = 0; e < 3; ++e)
        longest = std::max(longest, std::hypot(uv[size_t((e + 1) % 3)][0] - uv[size_t(e)][0],
                                               uv[size_t((e + 1) % 3)][1] - uv[size_t(e)][1]));
    return longest;
}

}  // namespace detail

namespace {

bool finiteUvs(const std::array<std::array<double, 2>, 3>& uv) {
    for (const auto& c : uv)
        if (!std::isfinite(c[0]) || !std::isfinite(c[1])) return false;
    return true;
}

Status checkSet(const std::vector<BakeInput>& inputs) {
    if (inputs.empty()) return invalidArgument("bake: no textures to bake");
    const BakeInput& first = inputs[0];
    for (size_t x = 1; x < inputs.size(); ++x) {
        const BakeInput& in = inputs[x];
        if (!sharesPrimitives(inputs, x) || !(in.root == first.root) || in.depth != first.depth ||
            in.localDepthLimit != first.localDepthLimit)
            return invalidArgument("bake: texture " + std::to_string(x) +
                                   " differs from the first in its primitives, root cube or depths");
    }
    return Status::ok();
}

}  // namespace

Result<Octree> bakeUvMaps(const BakeInput& input, RasterReport* report,
                          std::function<void(uint64_t done, uint64_t total)> progress) {
    OCTEX_ASSIGN_OR_RETURN(std::vector<Octree> trees,
                           bakeUvMapSet(std::vector<BakeInput>{input}, report, std::move(progress)));
    return std::move(trees[0]);
}

Result<std::vector<Octree>> bakeUvMapSet(const std::vector<BakeInput>& inputs, RasterReport* report,
                                         std::function<void(uint64_t done, uint64_t total)> progress,
                                         std::vector<std::array<double, 3>>* centroids) {
    OCTEX_RETURN_IF_ERROR(checkSet(inputs));
    std::vector<detail::BakeTriangles> flat;
    int finestMap = 0;
    for (const BakeInput& in : inputs) {
        OCTEX_ASSIGN_OR_RETURN(detail::BakeTriangles t, detail::bakeTriangles(in));
        finestMap = std::max(finestMap, t.finestMap);
        flat.push_back(std::move(t));
    }
    RasterInput raster;
    raster.layout = inputs[0].layout;
    for (size_t x = 1; x < inputs.size(); ++x) raster.moreLayouts.push_back(inputs[x].layout);
    raster.root = inputs[0].root;
    raster.triangleDepths = triangleDepths(inputs);
    raster.depth = deepestOf(inputs[0].depth, raster.triangleDepths);
    raster.triangles = flat[0].triangles;
    raster.surfaces = flat[0].surfaces;
    // The UVs that set a triangle's samples: the longest on it of any texture
    // (so each texture gets at least the samples it would alone); UVs that
    // are not finite in any texture, so that the rasterizer skips the triangle.
    raster.cornerUvs = flat[0].cornerUvs;
    for (size_t t = 0; t < raster.cornerUvs.size(); ++t)
        for (size_t x = 1; x < flat.size() && finiteUvs(raster.cornerUvs[t]); ++x)
            if (!finiteUvs(flat[x].cornerUvs[t]) ||
                detail::longestUvEdge(flat[x].cornerUvs[t]) > detail::longestUvEdge(raster.cornerUvs[t]))
                raster.cornerUvs[t] = flat[x].cornerUvs[t];
    std::vector<const BakeInput*> inputPointers;
    std::vector<const detail::BakeTriangles*> trianglePointers;
    for (size_t x = 0; x < inputs.size(); ++x) {
        inputPointers.push_back(&inputs[x]);
        trianglePointers.push_back(&flat[x]);
    }
    const detail::MaterialColorSource color(std::move(inputPointers), std::move(trianglePointers));
    raster.color = &color;
    RasterOptions options;
    options.conflictTolerance = inputs[0].conflictTolerance;
    options.limits = inputs[0].limits;
    if (finestMap > 0) options.uvSpacing = 0.5 / finestMap;
    options.progress = std::move(progress);
    OCTEX_ASSIGN_OR_RETURN(std::vector<Octree> trees, rasterizeSurfaces(raster, options, report, centroids));
    return trees;
}

}  // namespace octex
