// The scene's triangles for rendering and culling (scene_geometry.h).
#include "octex/scene_geometry.h"

#include "octex/vec3.h"

namespace octex {

std::vector<RenderMesh> renderMeshes(const GltfScene& scene) {
    std::vector<RenderMesh> meshes;
    meshes.reserve(scene.primitives.size());
    for (const GltfPrimitive& p : scene.primitives) {
        RenderMesh m;
        m.rest = p.mesh.positions;
        m.posed = p.posedPositions.empty() ? p.mesh.positions : p.posedPositions;
        m.triangles = p.mesh.triangles;
        meshes.push_back(std::move(m));
    }
    return meshes;
}

std::vector<RasterTriangle> restTriangles(const GltfScene& scene) {
    std::vector<RasterTriangle> out;
    out.reserve(scene.triangleCount());
    for (const GltfPrimitive& p : scene.primitives)
        for (const auto& t : p.mesh.triangles)
            out.push_back({toDouble(p.mesh.positions[t[0]]), toDouble(p.mesh.positions[t[1]]),
                           toDouble(p.mesh.positions[t[2]])});
    return out;
}

}  // namespace octex
