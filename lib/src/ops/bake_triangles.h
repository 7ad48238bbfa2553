// The triangles of a bake in texture space and the colour source sampling their materials: shared by
// bakeUvMaps (uv_bake.cpp) and fitUvMaps (uv_fit.cpp), so both read the maps the same way (internal to lib/src/ops).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "octex/rasterize.h"
#include "octex/status.h"
#include "octex/uv_bake.h"

namespace octex::detail {

/// Every triangle of a BakeInput's primitives, in primitive order.
struct BakeTriangles {
    std::vector<RasterTriangle> triangles;                        ///< corners in texture space
    std::vector<std::array<std::array<double, 2>, 3>> cornerUvs;  ///< transformed UVs; zeros without a map
    std::vector<uint32_t> material;                               ///< index into BakeInput::materials
    std::vector<uint32_t> surfaces;                               ///< BakePrimitive::surface
    int finestMap = 0;                                            ///< the largest width or height of a map used
    /// Only for BakeInput::normals, per triangle: its corners' normals (the
    /// face's, not unit, where the mesh has none) and tangents (zeros where
    /// the primitive has none).
    std::vector<std::array<std::array<double, 3>, 3>> cornerNormals;
    std::vector<std::array<std::array<double, 4>, 3>> cornerTangents;
};

/// The input's triangles. InvalidArgument for a primitive without a mesh, a
/// material index out of range, a map without one UV per vertex, or normals
/// or tangents not one per vertex.
Result<BakeTriangles> bakeTriangles(const BakeInput& input);

/// The longest edge of a triangle's UVs.
double longestUvEdge(const std::array<std::array<double, 2>, 3>& uv);

/// The colour of each sample for each texture x (ColorSource's order) from
/// its triangle's material in inputs[x]: offset + scale · map(uv), the map
/// sampled bilinearly through the material's wrap modes (white without a
/// map) at the UV of the sample's barycentrics in triangles[x].cornerUvs;
/// for a normal-map input, that texel turned into a biased texture-space
/// normal (uv_bake.h). Thread-safe.
class MaterialColorSource final : public ColorSource {
public:
    /// One entry each per texture (triangles[x] = bakeTriangles(*inputs[x]));
    /// all must outlive the source.
    MaterialColorSource(std::vector<const BakeInput*> inputs, std::vector<const BakeTriangles*> triangles);

    void sample(const SurfaceSample* samples, size_t count, float* out) const override;

private:
    std::vector<const BakeInput*> m_inputs;
    std::vector<const BakeTriangles*> m_triangles;
};

}  // namespace octex::detail
