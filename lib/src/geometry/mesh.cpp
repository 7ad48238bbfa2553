#include "octex/mesh.h"

#include <cmath>
#include <string>

namespace octex {

std::array<double, 3> Aabb::extent() const {
    if (empty()) return {0.0, 0.0, 0.0};
    return {max[0] - min[0], max[1] - min[1], max[2] - min[2]};
}

void Aabb::extend(const std::array<double, 3>& p) {
    if (empty()) {
        min = p;
        max = p;
        return;
    }
    for (int a = 0; a < 3; ++a) {
        if (p[a] < min[a]) min[a] = p[a];
        if (p[a] > max[a]) max[a] = p[a];
    }
}

Aabb TriangleMesh::bounds() const {
    Aabb box;
    for (const auto& p : positions) box.extend({p[0], p[1], p[2]});
    return box;
}

Status validateMesh(const TriangleMesh& mesh) {
    const size_t n = mesh.positions.size();
    if (!mesh.normals.empty() && mesh.normals.size() != n)
        return invalidArgument("mesh has " + std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) +
                               " positions");
    if (!mesh.uvs.empty() && mesh.uvs.size() != n)
        return invalidArgument("mesh has " + std::to_string(mesh.uvs.size()) + " UVs for " + std::to_string(n) +
                               " positions");
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (uint32_t index : mesh.triangles[t]) {
            if (index >= n)
                return invalidArgument("triangle " + std::to_string(t) + " uses vertex " + std::to_string(index) +
                                       " of " + std::to_string(n));
        }
    }
    return Status::ok();
}

Status validateImage(const Image& image) {
    if (image.width <= 0 || image.height <= 0)
        return invalidArgument("image size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                               " is empty");
    if (image.channels < 1 || image.channels > 4)
        return invalidArgument("image has " + std::to_string(image.channels) + " channels (1 to 4 allowed)");
    const size_t expected =
        static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * static_cast<size_t>(image.channels);
    if (image.pixels.size() != expected)
        return invalidArgument("image holds " + std::to_string(image.pixels.size()) + " bytes, " +
                               std::to_string(expected) + " expected");
    return Status::ok();
}

namespace {
// floor(t * n) wrapped into [0, n): the REPEAT wrap of a texel coordinate.
int wrapTexel(double t, int n) {
    double f = std::floor(t * n);
    if (!std::isfinite(f)) return 0;
    double m = std::fmod(f, static_cast<double>(n));
    if (m < 0) m += n;
    int i = static_cast<int>(m);
    return i >= n ? n - 1 : i;  // guards the rounding of fmod on huge values
}
}  // namespace

std::array<uint8_t, 4> sampleNearest(const Image& image, const std::array<double, 2>& uv) {
    std::array<uint8_t, 4> out{{0, 0, 0, 0}};
    const uint8_t* p = image.texel(wrapTexel(uv[0], image.width), wrapTexel(uv[1], image.height));
    for (int c = 0; c < image.channels && c < 4; ++c) out[static_cast<size_t>(c)] = p[c];
    return out;
}

}  // namespace octex
