// Tangent-space normals to texture space, and the biased storage of normals (normal_map.h).
#include "octex/normal_map.h"

#include <cmath>

#include "octex/vec3.h"

namespace octex {

namespace {

Vec3d unit(const Vec3d& v) {
    const double l = length(v);
    return l > 0.0 ? Vec3d{v[0] / l, v[1] / l, v[2] / l} : Vec3d{0.0, 0.0, 0.0};
}

}  // namespace

std::array<double, 3> tangentToTextureNormal(const float* rgb, double scale, const std::array<double, 3>& normal,
                                             const std::array<double, 4>& tangent) {
    Vec3d n = unit(normal);
    if (!isFinite(n) || length(n) == 0.0) n = {0.0, 0.0, 1.0};
    // Gram–Schmidt: the tangent's part orthogonal to the normal.
    const Vec3d t0{tangent[0], tangent[1], tangent[2]};
    const double along = dot(t0, n);
    const Vec3d t = unit(Vec3d{t0[0] - along * n[0], t0[1] - along * n[1], t0[2] - along * n[2]});
    if (!isFinite(t) || length(t) < 0.5) return n;
    const double w = tangent[3] < 0.0 ? -1.0 : 1.0;
    const Vec3d c = cross(n, t);
    const Vec3d b{w * c[0], w * c[1], w * c[2]};
    const double x = (2.0 * double(rgb[0]) - 1.0) * scale;
    const double y = (2.0 * double(rgb[1]) - 1.0) * scale;
    const double z = 2.0 * double(rgb[2]) - 1.0;
    const Vec3d v =
        unit(Vec3d{x * t[0] + y * b[0] + z * n[0], x * t[1] + y * b[1] + z * n[1], x * t[2] + y * b[2] + z * n[2]});
    return isFinite(v) && length(v) > 0.0 ? v : n;
}

std::array<float, 3> biasNormal(const std::array<double, 3>& n) {
    return {float(0.5 * (n[0] + 1.0)), float(0.5 * (n[1] + 1.0)), float(0.5 * (n[2] + 1.0))};
}

std::array<float, 3> unbiasNormal(const float* biased) {
    const Vec3d v{2.0 * double(biased[0]) - 1.0, 2.0 * double(biased[1]) - 1.0, 2.0 * double(biased[2]) - 1.0};
    const double l = length(v);
    if (!std::isfinite(l) || l < 1e-6) return {0.0f, 0.0f, 0.0f};
    return {float(v[0] / l), float(v[1] / l), float(v[2] / l)};
}

}  // namespace octex
