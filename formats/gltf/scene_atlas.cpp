// A scene as one mesh for the atlas, and the atlas back on its primitives (scene_atlas.h).
#include "octex/scene_atlas.h"

#include <algorithm>
#include <limits>
#include <string>
#include <tuple>

namespace octex {

Result<SceneMesh> sceneMesh(const GltfScene& scene) {
    SceneMesh mesh;
    uint64_t vertices = 0;
    for (const GltfPrimitive& p : scene.primitives) vertices += p.mesh.positions.size();
    if (vertices > std::numeric_limits<uint32_t>::max() - 1)
        return invalidArgument(scene.path + ": " + std::to_string(vertices) + " vertices, more than an atlas takes");
    mesh.positions.reserve(size_t(vertices));
    for (const GltfPrimitive& p : scene.primitives) {
        const uint32_t first = uint32_t(mesh.positions.size());
        mesh.firstVertex.push_back(first);
        mesh.firstTriangle.push_back(mesh.triangles.size());
        mesh.positions.insert(mesh.positions.end(), p.mesh.positions.begin(), p.mesh.positions.end());
        for (const auto& t : p.mesh.triangles) mesh.triangles.push_back({{first + t[0], first + t[1], first + t[2]}});
    }
    return mesh;
}

std::vector<AtlasPrimitiveUvs> atlasPrimitiveUvs(const GltfScene& scene, const SceneMesh& mesh, const Atlas& atlas) {
    std::vector<AtlasPrimitiveUvs> out(scene.primitives.size());
    const double size = double(atlas.packing.size);
    // (primitive vertex, chart, chart vertex) -> new vertex; chart -1 for a degenerate triangle's corner.
    std::vector<std::tuple<uint32_t, int32_t, uint32_t, uint32_t>> keys;
    for (size_t p = 0; p < scene.primitives.size(); ++p) {
        const GltfPrimitive& prim = scene.primitives[p];
        AtlasPrimitiveUvs& uvs = out[p];
        const uint64_t firstTriangle = mesh.firstTriangle[p];
        keys.clear();
        for (size_t t = 0; t < prim.mesh.triangles.size(); ++t) {
            const size_t global = size_t(firstTriangle + t);
            const int32_t c = atlas.param.chartOf[global];
            for (int i = 0; i < 3; ++i) {
                const uint32_t vertex = prim.mesh.triangles[t][size_t(i)];
                const uint32_t chartVertex =
                    c < 0 ? uint32_t(t * 3 + size_t(i))
                          : atlas.param.charts[size_t(c)].corners[size_t(atlas.cornerOf[global])][size_t(i)];
                keys.push_back({vertex, c, chartVertex, uint32_t(t * 3 + size_t(i))});
            }
        }
        std::sort(keys.begin(), keys.end());
        uvs.triangles.assign(prim.mesh.triangles.size(), {{0, 0, 0}});
        uvs.triangleMap.assign(prim.mesh.triangles.size(), 0);
        for (size_t i = 0; i < keys.size(); ++i) {
            const auto& [vertex, c, chartVertex, corner] = keys[i];
            if (i == 0 || std::get<0>(keys[i - 1]) != vertex || std::get<1>(keys[i - 1]) != c ||
                std::get<2>(keys[i - 1]) != chartVertex) {
                uvs.sourceVertex.push_back(vertex);
                std::array<float, 2> uv{{0.0f, 0.0f}};
                if (c >= 0) {
                    const auto& texel = atlas.packing.charts[size_t(c)].texels[chartVertex];
                    uv = {float(texel[0] / size), float(texel[1] / size)};
                }
                uvs.uvs.push_back(uv);
            }
            uvs.triangles[corner / 3][corner % 3] = uint32_t(uvs.sourceVertex.size() - 1);
            if (c >= 0) uvs.triangleMap[corner / 3] = atlas.packing.charts[size_t(c)].map;
        }
    }
    return out;
}

}  // namespace octex
