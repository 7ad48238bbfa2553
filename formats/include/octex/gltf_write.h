// Writing a textured mesh as glTF 2.0 (separate files: .gltf + .bin + PNG).
//
// The adapter between octex::TriangleMesh and tinygltf: no tinygltf type
// appears here.
#pragma once

#include <string>

#include "octex/mesh.h"
#include "octex/status.h"

namespace octex {

/// Writes `mesh` with `baseColor` as its base colour map to `gltfPath`
/// (DIR/NAME.gltf), with DIR/NAME.bin (positions, normals when present,
/// TEXCOORD_0, uint32 indices) and DIR/NAME_baseColor.png beside it.
///
/// One scene, one node, one mesh with one triangle primitive, one material
/// (metallic 0, roughness 1, pbrMetallicRoughness.baseColorTexture = the PNG,
/// sampled with LINEAR filters and REPEAT wrapping). POSITION carries its
/// accessor min/max. The mesh's UVs are written as they are (glTF convention,
/// v = 0 at the top of the image). URIs are percent-encoded where NAME needs it.
///
/// All three files are written in a temporary directory inside DIR and then
/// renamed into place (the .gltf last), so a failure leaves none of them half
/// written and never a .gltf pointing to missing files.
///  - InvalidArgument: the mesh is invalid or has no UVs, the image is invalid,
///    or the path is empty or has no file name.
///  - Io: a file cannot be created or written.
Status writeGltf(const TriangleMesh& mesh, const Image& baseColor, const std::string& gltfPath);

/// The path check writeGltf() makes first, for a caller to make before its
/// work: InvalidArgument when the path is empty or names no file (ends in
/// '/', ".", "..").
Status checkGltfOutputPath(const std::string& gltfPath);

}  // namespace octex
