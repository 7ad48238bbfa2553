// A loaded glTF scene's triangles as the library's algorithms take them: the
// meshes a RenderScene traces (oct-render, oct-paint-merge) and the triangles
// culling meets (oct-cull, oct-paint-merge).
#pragma once

#include <vector>

#include "octex/gltf_read.h"
#include "octex/render.h"
#include "octex/triangle_cells.h"

namespace octex {

/// The scene's primitives as render meshes, in primitive order: rest
/// positions (texture space once applyParts() has moved them) for the
/// look-ups, the posed ones for the rays (the rest positions where the scene
/// was not posed).
std::vector<RenderMesh> renderMeshes(const GltfScene& scene);

/// Every triangle of the scene's primitives at its rest positions, in
/// primitive and triangle order.
std::vector<RasterTriangle> restTriangles(const GltfScene& scene);

}  // namespace octex
