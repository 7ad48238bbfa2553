// Three-component double vectors: difference, cross and dot products, length, triangle area.
//
// The functions spell out each expression in one fixed order, so that every
// caller gets the same bits (the same-bytes tests depend on it).
#pragma once

#include <array>
#include <cmath>

namespace octex {

using Vec3d = std::array<double, 3>;

/// A float vector in double precision (exact).
inline Vec3d toDouble(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

/// a - b.
inline Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

/// a × b.
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// a · b.
inline double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// |a|.
inline double length(const Vec3d& a) { return std::sqrt(dot(a, a)); }

/// Whether every component is finite.
inline bool isFinite(const Vec3d& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

/// Area of triangle (a, b, c): half the length of (b - a) × (c - a).
inline double triangleArea(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    return 0.5 * length(cross(sub(b, a), sub(c, a)));
}

}  // namespace octex
