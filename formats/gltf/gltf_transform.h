// 4x4 transforms of the glTF adapter (column-major, like glTF), in double precision.
// Private to formats/gltf: no tinygltf type here.
#pragma once

#include <array>

namespace octex::gltf_detail {

using Mat4 = std::array<double, 16>;  ///< column-major, like glTF
using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  ///< x, y, z, w (glTF order)

inline constexpr Mat4 kIdentity{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};

/// A node's translation, rotation and scale (glTF defaults: 0, identity, 1).
struct Trs {
    Vec3 translation{{0.0, 0.0, 0.0}};
    Quat rotation{{0.0, 0.0, 0.0, 1.0}};
    Vec3 scale{{1.0, 1.0, 1.0}};
};

Mat4 mul(const Mat4& a, const Mat4& b);
Vec3 transformPoint(const Mat4& m, const Vec3& p);
/// The upper 3x3 applied to a direction (no translation).
Vec3 transformDirection(const Mat4& m, const Vec3& d);
/// Determinant of the upper 3x3.
double det3(const Mat4& m);
/// The normal matrix (inverse transpose of the upper 3x3) up to a positive
/// factor, row-major: the cofactor matrix, negated when the determinant is negative.
std::array<double, 9> normalMatrix(const Mat4& m);
/// A normal through a normal matrix, renormalised (left as is when its length is 0 or not finite).
Vec3 transformNormal(const std::array<double, 9>& c, const Vec3& n);
/// T * R * S, the rotation normalised first (left as identity when its length is 0).
Mat4 trsMatrix(const Trs& trs);

}  // namespace octex::gltf_detail
