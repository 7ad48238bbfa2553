// Reading a model for the tools: glTF 2.0 (gltf_read.h) or Wavefront OBJ,
// through one entry, into the same scene (DESIGN.md §1, §9).
#pragma once

#include <string>

#include "octex/gltf_read.h"

namespace octex {

/// Loads `path`: a Wavefront OBJ when its name ends in ".obj" (any case),
/// else a glTF (loadGltfScene).
///
/// OBJ: `v` positions as the rest pose (texture space), `vt` as UV set 0
/// (v flipped to glTF's convention: v down from the top of the image), `vn`
/// ignored; its polygons kept as polygons for subdivision (then refined as
/// GltfLoadOptions::subdivision says; with no `scheme` an OBJ is not
/// subdivided), else fanned into triangles from each face's first corner.
/// One primitive per object (`o`/`g`) and material (`usemtl`), in file order,
/// meshIndex its object, primitiveIndex its place among the object's. `mtllib`
/// files (beside the OBJ, under the same outside-path rule as a glTF's URIs)
/// give materials: `map_Kd` the baseColor map (REPEAT, UV set 0; its options
/// ignored), `Kd` and `d` the baseColorFactor where there is no map_Kd.
/// Subdivision tags (`t crease 2/1 a b sharpness`, `t corner 1/1 v
/// sharpness`, 0-based vertex indices as OpenSubdiv's own shapes write them)
/// become creases and corners. No animation: poseSeconds poses nothing.
///
/// OBJ errors, one line starting with `path: ` (InvalidData unless said):
/// the file cannot be read (Io), tinyobjloader's parse error, a face of
/// fewer than 3 or more than kMaxCageFaceEdges corners ("line 12: a face of
/// 300 corners"), an index past the `v` or `vt` lists, a face with `vt` on
/// some corners and not on others, or without `vt` in an object whose other
/// faces have them, a position or UV not finite, a tag naming a missing
/// vertex or edge, a material file outside the folder or not a regular
/// file, no faces at all ("no triangles"); and refineCage's when subdividing.
Result<GltfScene> loadScene(const std::string& path, const GltfLoadOptions& options);

}  // namespace octex
