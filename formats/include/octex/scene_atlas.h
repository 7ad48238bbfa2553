// A loaded glTF scene's triangles as one mesh for makeAtlas (atlas.h), and
// the atlas brought back to the scene's primitives for writeAtlasGltf
// (gltf_atlas.h): oct2atlas's glue.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/atlas.h"
#include "octex/gltf_atlas.h"
#include "octex/gltf_read.h"

namespace octex {

/// Every primitive's vertices and triangles, in primitive order, as one mesh.
struct SceneMesh {
    std::vector<std::array<float, 3>> positions;  ///< rest positions (texture space once applyParts() has moved them)
    std::vector<std::array<uint32_t, 3>> triangles;
    std::vector<uint32_t> firstVertex;    ///< per primitive: its first vertex in `positions`
    std::vector<uint64_t> firstTriangle;  ///< per primitive: its first triangle in `triangles`
};

/// The scene's mesh. InvalidArgument past 2^32 - 2 vertices.
Result<SceneMesh> sceneMesh(const GltfScene& scene);

/// The atlas of sceneMesh(scene) brought back to the primitives: one new
/// vertex per (primitive vertex, chart vertex) a triangle corner joins, its
/// UV the chart vertex's texel position over the map size; a degenerate
/// triangle (in no chart) gets corners of their own at UV (0, 0) and map 0.
std::vector<AtlasPrimitiveUvs> atlasPrimitiveUvs(const GltfScene& scene, const SceneMesh& mesh, const Atlas& atlas);

}  // namespace octex
