// Tangent frames of glTF primitives in texture space (gltf_tangents.h).
#include "gltf_tangents.h"

#include <cmath>

#include "octex/vec3.h"

namespace octex::gltf_detail {

namespace {

Vec3d scaled(const Vec3d& v, double s) { return {v[0] * s, v[1] * s, v[2] * s}; }
Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

/// `v` made unit, or (0, 0, 0) when its length is 0 or not finite.
Vec3d unitOrZero(const Vec3d& v) {
    const double len = length(v);
    return len > 0 && std::isfinite(len) ? scaled(v, 1.0 / len) : Vec3d{0.0, 0.0, 0.0};
}

/// A unit vector orthogonal to the unit `n`, from the axis least aligned with
/// it; (1, 0, 0) when `n` is zero.
Vec3d perpendicular(const Vec3d& n) {
    if (length(n) == 0) return {1.0, 0.0, 0.0};
    const double ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
    const Vec3d axis = ax <= ay && ax <= az ? Vec3d{1.0, 0.0, 0.0}
                       : ay <= az           ? Vec3d{0.0, 1.0, 0.0}
                                            : Vec3d{0.0, 0.0, 1.0};
    return unitOrZero(sub(axis, scaled(n, dot(axis, n))));
}

/// `t` without its part along the unit `n` (unchanged when `n` is zero).
Vec3d orthogonalTo(const Vec3d& t, const Vec3d& n) { return sub(t, scaled(n, dot(t, n))); }

std::array<float, 4> packed(const Vec3d& t, double w) {
    return {static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]), static_cast<float>(w)};
}

/// One handedness's area-weighted sums at a vertex.
struct Sums {
    Vec3d tangent{0.0, 0.0, 0.0};
    Vec3d bitangent{0.0, 0.0, 0.0};
    double area = 0.0;
};

}  // namespace

Status textureSpaceTangents(const Mat4& nodeWorld, const std::vector<Mat4>& skinMats, const Values& tangents,
                            const std::vector<std::array<float, 3>>& normals, const std::string& what,
                            std::vector<std::array<float, 4>>& out) {
    const size_t n = tangents.count;
    out.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3d t{tangents.at(i, 0), tangents.at(i, 1), tangents.at(i, 2)};
        const double w = tangents.at(i, 3);
        if (!isFinite(t) || !std::isfinite(w)) return invalidData(what + std::to_string(i) + " is not finite");
        if (length(t) == 0) return invalidData(what + std::to_string(i) + " has zero length");
        const Mat4& m = skinMats.empty() ? nodeWorld : skinMats[i];
        const Vec3d nrm = normals.empty() ? Vec3d{0.0, 0.0, 0.0} : toDouble(normals[i]);
        const Vec3d carried = transformDirection(m, t);
        const Vec3d ortho = orthogonalTo(carried, nrm);
        const double len = length(ortho);
        const Vec3d unit =
            len > 1e-6 * length(carried) && std::isfinite(len) ? scaled(ortho, 1.0 / len) : perpendicular(nrm);
        const double sign = (w < 0 ? -1.0 : 1.0) * (det3(m) < 0 ? -1.0 : 1.0);
        out[i] = packed(unit, sign);
    }
    return Status::ok();
}

std::vector<std::array<float, 4>> generateTangents(const TriangleMesh& mesh,
                                                   const std::vector<std::array<float, 2>>& uvs,
                                                   const GltfTextureTransform* transform) {
    const size_t n = mesh.positions.size();
    std::vector<std::array<Sums, 2>> sums(n);  // [0]: w = +1, [1]: w = -1
    std::vector<Vec3d> geometric(n, Vec3d{0.0, 0.0, 0.0});
    auto mapped = [&](uint32_t v) {
        const std::array<double, 2> uv{uvs[v][0], uvs[v][1]};
        return transform ? transform->apply(uv) : uv;
    };
    for (const auto& tri : mesh.triangles) {
        const Vec3d p0 = toDouble(mesh.positions[tri[0]]);
        const Vec3d e1 = sub(toDouble(mesh.positions[tri[1]]), p0);
        const Vec3d e2 = sub(toDouble(mesh.positions[tri[2]]), p0);
        const Vec3d face = cross(e1, e2);  // front-facing (counter-clockwise), twice the area
        for (uint32_t v : tri) geometric[v] = add(geometric[v], face);
        const double area = 0.5 * length(face);
        const auto q0 = mapped(tri[0]), q1 = mapped(tri[1]), q2 = mapped(tri[2]);
        const double du1 = q1[0] - q0[0], dv1 = q1[1] - q0[1], du2 = q2[0] - q0[0], dv2 = q2[1] - q0[1];
        const double det = du1 * dv2 - du2 * dv1;  // twice the signed UV area
        if (!(area > 0) || !std::isfinite(area) ||
            !(std::abs(det) > 1e-12 * (std::abs(du1 * dv2) + std::abs(du2 * dv1))))
            continue;
        // e1 = T du1 + V dv1, e2 = T du2 + V dv2 with T = dP/du, V = dP/dv:
        // T = (e1 dv2 - e2 dv1) / det, -V = (e1 du2 - e2 du1) / det. Only the
        // directions matter, so only det's sign is applied.
        const double s = det > 0 ? 1.0 : -1.0;
        const Vec3d t = unitOrZero(scaled(sub(scaled(e1, dv2), scaled(e2, dv1)), s));
        const Vec3d b = unitOrZero(scaled(sub(scaled(e1, du2), scaled(e2, du1)), s));
        if (length(t) == 0 || length(b) == 0) continue;
        // The triangle's w: dot(cross(face, T), -V) = -face · (T × V) = -|face|² / det.
        const size_t hand = det < 0 ? 0 : 1;
        for (uint32_t v : tri) {
            Sums& sv = sums[v][hand];
            sv.tangent = add(sv.tangent, scaled(t, area));
            sv.bitangent = add(sv.bitangent, scaled(b, area));
            sv.area += area;
        }
    }
    std::vector<std::array<float, 4>> out(n);
    for (size_t v = 0; v < n; ++v) {
        Vec3d nrm = mesh.normals.empty() ? Vec3d{0.0, 0.0, 0.0} : unitOrZero(toDouble(mesh.normals[v]));
        if (length(nrm) == 0) nrm = unitOrZero(geometric[v]);
        const size_t hand = sums[v][1].area > sums[v][0].area ? 1 : 0;
        const Sums& s = sums[v][hand];
        const double handW = hand == 0 ? 1.0 : -1.0;
        const Vec3d ortho = orthogonalTo(s.tangent, nrm);
        const double len = length(ortho);
        if (!(s.area > 0) || !(len > 1e-6 * s.area) || !std::isfinite(len)) {
            out[v] = packed(perpendicular(nrm), handW);
            continue;
        }
        const Vec3d t = scaled(ortho, 1.0 / len);
        const double d = dot(cross(nrm, t), s.bitangent);
        out[v] = packed(t, d > 0 ? 1.0 : d < 0 ? -1.0 : handW);
    }
    return out;
}

}  // namespace octex::gltf_detail
