// finishScene, cageOfTriangles, subdividePrimitive (scene_finish.h).
#include "scene_finish.h"

#include "../gltf/gltf_tangents.h"

#include <xxhash.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace octex::scene_detail {

namespace {

void putU64(XXH3_state_t* st, uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    XXH3_64bits_update(st, b, 8);
}

// GltfScene::meshFingerprint.
std::string fingerprint(const GltfScene& scene) {
    XXH3_state_t* st = XXH3_createState();
    XXH3_64bits_reset(st);
    std::vector<unsigned char> buf;
    for (const GltfPrimitive& p : scene.primitives) {
        putU64(st, p.mesh.positions.size());
        putU64(st, p.mesh.triangles.size());
        buf.clear();
        buf.reserve(p.mesh.positions.size() * 24);
        for (const auto& pos : p.mesh.positions)
            for (float f : pos) {
                const double d = f;
                uint64_t bits;
                std::memcpy(&bits, &d, 8);
                for (int i = 0; i < 8; ++i) buf.push_back(static_cast<unsigned char>(bits >> (8 * i)));
            }
        for (const auto& t : p.mesh.triangles)
            for (uint32_t v : t)
                for (int i = 0; i < 4; ++i) buf.push_back(static_cast<unsigned char>(v >> (8 * i)));
        XXH3_64bits_update(st, buf.data(), buf.size());
    }
    const uint64_t h = XXH3_64bits_digest(st);
    XXH3_freeState(st);
    static const char kHex[] = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 0; i < 16; ++i) out[static_cast<size_t>(i)] = kHex[(h >> (60 - 4 * i)) & 15];
    return out;
}

std::array<double, 3> toDouble(const std::array<float, 3>& p) { return {double(p[0]), double(p[1]), double(p[2])}; }

// Unit vertex normals: the area-weighted sum of the normals of the triangles
// at each position (vertices of equal position share it), (0, 0, 1) where
// that sum vanishes.
std::vector<std::array<float, 3>> hullNormals(const TriangleMesh& mesh) {
    std::map<std::array<float, 3>, std::array<double, 3>> sums;
    for (const auto& t : mesh.triangles) {
        const std::array<double, 3> a = toDouble(mesh.positions[t[0]]), b = toDouble(mesh.positions[t[1]]),
                                    c = toDouble(mesh.positions[t[2]]);
        const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (uint32_t corner : t) {
            std::array<double, 3>& sum = sums[mesh.positions[corner]];
            for (size_t k = 0; k < 3; ++k) sum[k] += n[k];
        }
    }
    std::vector<std::array<float, 3>> normals(mesh.positions.size(), {0.0f, 0.0f, 1.0f});
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const std::array<double, 3>& s = sums[mesh.positions[v]];
        const double length = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        if (length > 0.0 && std::isfinite(length))
            normals[v] = {float(s[0] / length), float(s[1] / length), float(s[2] / length)};
    }
    return normals;
}

}  // namespace

void finishScene(GltfScene& scene) {
    scene.bounds = Aabb();
    scene.posedBounds = Aabb();
    for (const GltfPrimitive& p : scene.primitives) {
        for (const auto& pos : p.mesh.positions) scene.bounds.extend({{pos[0], pos[1], pos[2]}});
        for (const auto& pos : p.posedPositions.empty() ? p.mesh.positions : p.posedPositions)
            scene.posedBounds.extend({{pos[0], pos[1], pos[2]}});
    }
    scene.meshFingerprint = fingerprint(scene);
}

PolygonCage cageOfTriangles(const GltfPrimitive& primitive) {
    const TriangleMesh& mesh = primitive.mesh;
    PolygonCage cage;
    std::map<std::array<float, 3>, uint32_t> welded;
    std::vector<uint32_t> cageVertex(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const auto [it, added] = welded.emplace(mesh.positions[v], uint32_t(cage.positions.size()));
        if (added) {
            cage.positions.push_back(toDouble(mesh.positions[v]));
            if (!primitive.posedPositions.empty()) cage.posedPositions.push_back(toDouble(primitive.posedPositions[v]));
        }
        cageVertex[v] = it->second;
    }
    for (const auto& t : mesh.triangles) {
        cage.faceSizes.push_back(3);
        for (uint32_t v : t) cage.faceVertices.push_back(cageVertex[v]);
    }
    for (const auto& set : primitive.uvSets) {
        PolygonCage::UvSet uv;
        std::map<std::pair<uint32_t, std::array<float, 2>>, uint32_t> values;
        for (const auto& t : mesh.triangles)
            for (uint32_t v : t) {
                const auto [it, added] =
                    values.emplace(std::make_pair(cageVertex[v], set[v]), uint32_t(uv.values.size()));
                if (added) uv.values.push_back(set[v]);
                uv.corners.push_back(it->second);
            }
        cage.uvSets.push_back(std::move(uv));
    }
    return cage;
}

Status subdividePrimitive(GltfPrimitive& primitive, const PolygonCage& cage, const SubdivisionOptions& options,
                          const GltfMaterial* material) {
    Result<RefinedSurface> refined = refineCage(cage, options);
    if (!refined)
        return refined.status().withContext("mesh " + std::to_string(primitive.meshIndex) + " primitive " +
                                            std::to_string(primitive.primitiveIndex));
    RefinedSurface& r = *refined;
    primitive.mesh.positions = std::move(r.hullPositions);
    primitive.mesh.triangles = std::move(r.triangles);
    primitive.mesh.normals = hullNormals(primitive.mesh);
    primitive.mesh.uvs.clear();
    primitive.uvSets = std::move(r.uvSets);
    primitive.tangents.clear();
    const GltfTextureRef* normalMap = material != nullptr ? material->map(GltfMapRole::Normal) : nullptr;
    if (normalMap && size_t(normalMap->uvSet()) < primitive.uvSets.size())
        primitive.tangents = gltf_detail::generateTangents(primitive.mesh, primitive.uvSets[size_t(normalMap->uvSet())],
                                                           normalMap->transform ? &*normalMap->transform : nullptr);
    primitive.posedPositions = r.posedPositions.empty() ? std::move(r.surfacePositions) : std::move(r.posedPositions);
    primitive.posedNormals.clear();
    return Status::ok();
}

}  // namespace octex::scene_detail
