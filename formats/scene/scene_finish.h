// What every model loader does last, and the subdivision of a loaded
// primitive (DESIGN.md §9). Private to formats.
#pragma once

#include "octex/gltf_read.h"
#include "octex/subdivision.h"

namespace octex::scene_detail {

/// Sets the scene's bounds (of the rest positions), meshFingerprint and
/// posedBounds (of each primitive's posedPositions, or its rest positions
/// where it has none).
void finishScene(GltfScene& scene);

/// The cage of a triangle primitive: its vertices welded where their rest
/// positions are equal (the first one's posed position kept), each UV set
/// face-varying (a value per welded vertex and UV).
PolygonCage cageOfTriangles(const GltfPrimitive& primitive);

/// The primitive's geometry replaced by `cage` refined (refineCage): the hull
/// points as its rest positions (texture space), the refined surface (posed
/// when the cage is) as posedPositions, the refined UV sets and triangles;
/// normals the hull's (area-weighted over the triangles at each hull point,
/// across UV seams); tangents generated from the normal map's UV set when
/// `material` (the primitive's, or null) has a normal map, else none; no
/// posed normals. Errors are refineCage's, naming the primitive ("mesh 0
/// primitive 1: ...").
Status subdividePrimitive(GltfPrimitive& primitive, const PolygonCage& cage, const SubdivisionOptions& options,
                          const GltfMaterial* material);

}  // namespace octex::scene_detail
