#include "gltf_triangles.h"

#include "gltf_accessor.h"

#include <tiny_gltf.h>

namespace octex::gltf_detail {

Result<TriangleList> fileTriangles(const tinygltf::Model& model, const tinygltf::Primitive& prim, size_t vertexCount,
                                   const std::string& context) {
    // Vertex indices of the primitive's corners, in the primitive's order.
    std::vector<uint32_t> corners;
    if (prim.indices >= 0) {
        OCTEX_ASSIGN_OR_RETURN(Values idx, readAccessor(model, prim.indices, context + ": indices: "));
        const int ct = model.accessors[static_cast<size_t>(prim.indices)].componentType;
        if (idx.components != 1 ||
            (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
            return invalidData(context + ": indices are not unsigned integer scalars");
        corners.resize(idx.count);
        for (size_t i = 0; i < idx.count; ++i) {
            const double v = idx.data[i];
            if (v >= static_cast<double>(vertexCount))
                return invalidData(context + ": index " + std::to_string(static_cast<uint64_t>(v)) + " is past the " +
                                   std::to_string(vertexCount) + " vertices");
            corners[i] = static_cast<uint32_t>(v);
        }
    } else {
        corners.resize(vertexCount);
        for (size_t i = 0; i < vertexCount; ++i) corners[i] = static_cast<uint32_t>(i);
    }
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    TriangleList tris;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        tris.reserve(corners.size() / 3);
        for (size_t i = 0; i + 2 < corners.size(); i += 3)
            tris.push_back({{corners[i], corners[i + 1], corners[i + 2]}});
        return tris;
    }
    for (size_t i = 0; i + 2 < corners.size(); ++i) {
        std::array<uint32_t, 3> t;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
            t = (i % 2 == 0) ? std::array<uint32_t, 3>{{corners[i], corners[i + 1], corners[i + 2]}}
                             : std::array<uint32_t, 3>{{corners[i + 1], corners[i], corners[i + 2]}};
        else
            t = {{corners[i + 1], corners[i + 2], corners[0]}};
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // strip restarts
        tris.push_back(t);
    }
    return tris;
}

}  // namespace octex::gltf_detail
