#include "gltf_transform.h"

#include <cmath>

namespace octex::gltf_detail {

Mat4 mul(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    return r;
}

Vec3 transformPoint(const Mat4& m, const Vec3& p) {
    return {{m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
             m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]}};
}

double det3(const Mat4& m) {
    return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
           m[8] * (m[1] * m[6] - m[5] * m[2]);
}

std::array<double, 9> normalMatrix(const Mat4& m) {
    auto e = [&](int row, int col) { return m[col * 4 + row]; };
    std::array<double, 9> c{};  // row-major
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
            const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            c[r * 3 + k] = e(r1, k1) * e(r2, k2) - e(r1, k2) * e(r2, k1);
        }
    if (det3(m) < 0)
        for (double& v : c) v = -v;
    return c;
}

Vec3 transformNormal(const std::array<double, 9>& c, const Vec3& n) {
    Vec3 r{{c[0] * n[0] + c[1] * n[1] + c[2] * n[2], c[3] * n[0] + c[4] * n[1] + c[5] * n[2],
            c[6] * n[0] + c[7] * n[1] + c[8] * n[2]}};
    const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (len > 0 && std::isfinite(len))
        for (double& v : r) v /= len;
    return r;
}

Vec3 transformDirection(const Mat4& m, const Vec3& d) {
    return {{m[0] * d[0] + m[4] * d[1] + m[8] * d[2], m[1] * d[0] + m[5] * d[1] + m[9] * d[2],
             m[2] * d[0] + m[6] * d[1] + m[10] * d[2]}};
}

Mat4 trsMatrix(const Trs& trs) {
    Mat4 t = kIdentity, r = kIdentity, s = kIdentity;
    t[12] = trs.translation[0];
    t[13] = trs.translation[1];
    t[14] = trs.translation[2];
    double x = trs.rotation[0], y = trs.rotation[1], z = trs.rotation[2], w = trs.rotation[3];
    const double len = std::sqrt(x * x + y * y + z * z + w * w);
    if (len > 0) {
        x /= len, y /= len, z /= len, w /= len;
        r[0] = 1 - 2 * (y * y + z * z);
        r[1] = 2 * (x * y + z * w);
        r[2] = 2 * (x * z - y * w);
        r[4] = 2 * (x * y - z * w);
        r[5] = 1 - 2 * (x * x + z * z);
        r[6] = 2 * (y * z + x * w);
        r[8] = 2 * (x * z + y * w);
        r[9] = 2 * (y * z - x * w);
        r[10] = 1 - 2 * (x * x + y * y);
    }
    s[0] = trs.scale[0];
    s[5] = trs.scale[1];
    s[10] = trs.scale[2];
    return mul(t, mul(r, s));
}

}  // namespace octex::gltf_detail
