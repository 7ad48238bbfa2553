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
};

/// The input's triangles. InvalidArgument for a primitive without a mesh, a
/// material index out of range, or a map without one UV per vertex.
Result<BakeTriangles> bakeTriangles(const BakeInput& input);

/// The colour of each sample from its triangle's material:
/// offset + scale · map(uv), the map sampled bilinearly through the
/// material's wrap modes (white without a map). Thread-safe.
class MaterialColorSource final : public ColorSource {
public:
    /// Both must outlive the source.
    MaterialColorSource(const std::vector<BakeMaterial>& materials, const std::vector<uint32_t>& triangleMaterial)
        : m_materials(materials), m_triangleMaterial(triangleMaterial) {}

    void sample(const SurfaceSample* samples, size_t count, float* out) const override;

private:
    const std::vector<BakeMaterial>& m_materials;
    const std::vector<uint32_t>& m_triangleMaterial;
};

}  // namespace octex::detail
