// posedShadingNormal: a rest normal through the inverse transpose of its triangle's deformation (render.h).
#include <optional>

#include "octex/render.h"
#include "octex/vec3.h"

namespace octex {

namespace {

// a · s.
Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

// The unit normal of a triangle's edges, or nothing where it has no area to
// rounding (|e1 × e2| at most 1e-14 of its squared edges).
std::optional<Vec3d> unitNormal(const Vec3d& e1, const Vec3d& e2) {
    const Vec3d c = cross(e1, e2);
    const double l = length(c);
    if (!(l > 1e-14 * (dot(e1, e1) + dot(e2, e2)))) return std::nullopt;
    return scaled(c, 1.0 / l);
}

}  // namespace

std::optional<std::array<double, 3>> posedShadingNormal(const std::array<std::array<double, 3>, 3>& restTriangle,
                                                        const std::array<std::array<double, 3>, 3>& posedTriangle,
                                                        const std::array<double, 3>& restNormal) {
    const Vec3d e1 = sub(restTriangle[1], restTriangle[0]), e2 = sub(restTriangle[2], restTriangle[0]);
    const Vec3d f1 = sub(posedTriangle[1], posedTriangle[0]), f2 = sub(posedTriangle[2], posedTriangle[0]);
    const std::optional<Vec3d> nr = unitNormal(e1, e2), np = unitNormal(f1, f2);
    if (!nr || !np) return std::nullopt;
    // A = P R⁻¹ with R = [e1 e2 nr] and P = [f1 f2 np] (columns), so
    // A⁻ᵀ n = P⁻ᵀ (Rᵀ n). Rᵀ n is n's components along the rest frame; P⁻ᵀ's
    // columns are the dual basis of P, (f2 × np, np × f1, f1 × f2) / det P,
    // and det P = |f1 × f2| > 0 drops out in the renormalising.
    const double x = dot(e1, restNormal), y = dot(e2, restNormal), z = dot(*nr, restNormal);
    const Vec3d a = scaled(cross(f2, *np), x), b = scaled(cross(*np, f1), y), c = scaled(cross(f1, f2), z);
    const Vec3d m{a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]};
    const double l = length(m);
    if (!(l > 0.0) || !std::isfinite(l)) return std::nullopt;
    return scaled(m, 1.0 / l);
}

}  // namespace octex
