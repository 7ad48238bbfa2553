// Tangent frames of a glTF primitive in texture space (GltfPrimitive::tangents,
// gltf_read.h): the file's TANGENT carried into texture space, or tangents
// generated from the normal map's UV set. Private to formats/gltf.
//
// Both give per vertex a unit tangent (xyz) orthogonal to the vertex normal
// and a handedness w = ±1, glTF's convention: the bitangent is
// w · cross(normal, tangent), pointing up the normal map's image (where its
// green channel points).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "gltf_accessor.h"
#include "gltf_transform.h"
#include "octex/gltf_read.h"
#include "octex/mesh.h"
#include "octex/status.h"

namespace octex::gltf_detail {

/// The file's TANGENT `tangents` (VEC4, one per vertex) into texture space:
/// each xyz through the linear part of its vertex's matrix (`skinMats[i]`, or
/// `nodeWorld` when skinMats is empty: the matrices the positions use), made
/// orthogonal to the texture-space normal `normals[i]` (when `normals` is not
/// empty) and renormalised; w reduced to its sign (0 counts as +1) and negated
/// where that matrix mirrors (det < 0).
///
/// Why negated: tangent vectors move by M, normals by M^-T (up to a positive
/// factor), and cross(M a, M b) = det(M) · M^-T · cross(a, b), so
/// cross(N', T') is sign(det M) times the direction of the carried bitangent
/// M·B. For M = diag(-1, 1, 1), N = (0, 0, 1), T = (1, 0, 0), w = 1: M·B =
/// (0, 1, 0) while cross(N', T') = (0, -1, 0), so w' = -1.
///
/// Where the carried tangent is parallel to the normal (or collapses under a
/// singular matrix), the tangent is any unit vector orthogonal to the normal
/// (as generateTangents falls back). InvalidData, one line, `what` followed by
/// the vertex index: a component not finite ("... 7 is not finite"), or an
/// xyz of zero length ("... 7 has zero length").
Status textureSpaceTangents(const Mat4& nodeWorld, const std::vector<Mat4>& skinMats, const Values& tangents,
                            const std::vector<std::array<float, 3>>& normals, const std::string& what,
                            std::vector<std::array<float, 4>>& out);

/// Tangents for `mesh` (texture-space positions, its normals or none, its
/// triangles counter-clockwise seen from the front) from the UV set `uvs` (one
/// per position) as the normal map reads it: through `transform`
/// (KHR_texture_transform) when it is not null. MikkTSpace's basis in spirit,
/// not bit for bit MikkTSpace (vertices are not split, weights differ):
///  - per triangle: tangent dP/du and bitangent −dP/dv (glTF's v runs down
///    the image, so image-up, which the map's green channel encodes, is −v),
///    each made unit; its handedness w = sign(dot(cross(Nf, dP/du), −dP/dv))
///    with Nf the face normal, which is −sign of the triangle's signed UV area;
///  - per vertex: the sums of its triangles' unit tangents and bitangents,
///    area-weighted (each triangle by its texture-space area), kept apart for
///    the two handednesses; the vertex takes the handedness whose triangles
///    have the larger area (a mirror seam that is not split goes with the
///    majority; a tie counts as w = +1) and that handedness's sums;
///  - the tangent is that sum made orthogonal to the vertex normal
///    (Gram–Schmidt) and unit; w = sign(dot(cross(N, T), B)) with B the
///    bitangent sum (the handedness taken when that dot is 0). N is the
///    vertex normal, or the geometric normal (the area-weighted sum of its
///    triangles' normals) where the mesh has no normals or the vertex's is 0.
/// Degenerate input: a triangle whose UVs span no area (to rounding) or
/// whose positions span none adds nothing; a vertex left without a tangent
/// (no such triangle, or the sum parallel to N) takes any unit vector
/// orthogonal to N (from the axis least aligned with it), w the handedness
/// taken (+1 when no triangle added anything), and (1, 0, 0) when it has no
/// normal either.
///
/// Positions are the node-transformed rest pose and triangles are re-wound
/// under mirroring transforms (loadGltfScene), so the UV handedness measured
/// here already includes a mirror: no further flip of w is needed.
std::vector<std::array<float, 4>> generateTangents(const TriangleMesh& mesh,
                                                   const std::vector<std::array<float, 2>>& uvs,
                                                   const GltfTextureTransform* transform);

}  // namespace octex::gltf_detail
