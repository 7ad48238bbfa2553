// Triangle–box overlap (separating axes) and Sutherland–Hodgman clipping.
#include "octex/triangle_box.h"

#include <algorithm>
#include <cmath>

namespace octex {
namespace {

// Whether `axis` separates the triangle (vertices relative to the box centre)
// from the box of half-extents h: strictly apart projections only.
bool separates(const Vec3d& axis, const Vec3d& v0, const Vec3d& v1, const Vec3d& v2, const Vec3d& h) {
    const double p0 = dot(axis, v0), p1 = dot(axis, v1), p2 = dot(axis, v2);
    const double r = h[0] * std::fabs(axis[0]) + h[1] * std::fabs(axis[1]) + h[2] * std::fabs(axis[2]);
    const double lo = std::min({p0, p1, p2}), hi = std::max({p0, p1, p2});
    return lo > r || hi < -r;
}

}  // namespace

bool triangleBoxOverlap(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& boxMin, const Vec3d& boxMax) {
    // Box axes first: the cheap bounding-box rejection, done on the original
    // coordinates so that it is exact (no centring rounding).
    for (int k = 0; k < 3; ++k) {
        if (std::min({a[k], b[k], c[k]}) > boxMax[k]) return false;
        if (std::max({a[k], b[k], c[k]}) < boxMin[k]) return false;
    }
    Vec3d centre, h;
    for (int k = 0; k < 3; ++k) {
        centre[k] = 0.5 * (boxMin[k] + boxMax[k]);
        h[k] = 0.5 * (boxMax[k] - boxMin[k]);
    }
    const Vec3d v0 = sub(a, centre), v1 = sub(b, centre), v2 = sub(c, centre);
    const Vec3d e[3] = {sub(v1, v0), sub(v2, v1), sub(v0, v2)};
    // The triangle's plane.
    if (separates(cross(e[0], e[1]), v0, v1, v2, h)) return false;
    // Edge × box axis.
    for (const Vec3d& edge : e) {
        const Vec3d axes[3] = {{0.0, -edge[2], edge[1]}, {edge[2], 0.0, -edge[0]}, {-edge[1], edge[0], 0.0}};
        for (const Vec3d& axis : axes)
            if (separates(axis, v0, v1, v2, h)) return false;
    }
    return true;
}

size_t clipToBoxPlane(const ClipVertex* in, size_t n, int plane, const Vec3d& boxMin, const Vec3d& boxMax,
                      ClipVertex* out) {
    const int axis = plane >> 1;
    const bool isMin = (plane & 1) == 0;
    const double bound = isMin ? boxMin[axis] : boxMax[axis];
    // Signed distance inside the half-space (>= 0 is kept: closed boxes).
    auto dist = [&](const ClipVertex& v) { return isMin ? v.position[axis] - bound : bound - v.position[axis]; };
    size_t m = 0;
    for (size_t i = 0; i < n; ++i) {
        const ClipVertex& p = in[i];
        const ClipVertex& q = in[(i + 1) % n];
        const double dp = dist(p), dq = dist(q);
        if (dp >= 0.0) out[m++] = p;
        if ((dp >= 0.0) != (dq >= 0.0)) {
            // The edge crosses the plane strictly inside (dp, dq of opposite signs, one nonzero).
            const double t = dp / (dp - dq);
            ClipVertex v;
            for (int k = 0; k < 3; ++k) {
                v.position[k] = p.position[k] + t * (q.position[k] - p.position[k]);
                v.bary[k] = p.bary[k] + t * (q.bary[k] - p.bary[k]);
            }
            v.position[axis] = bound;
            // Keep the rounding inside the planes already clipped against.
            for (int k = 0; k < axis; ++k) v.position[k] = std::clamp(v.position[k], boxMin[k], boxMax[k]);
            if (m < kClipBufferVertices) out[m++] = v;
        }
    }
    return m;
}

ClippedPolygon finishClip(const ClipVertex* vertices, size_t n) {
    ClippedPolygon poly;
    n = std::min(n, ClippedPolygon::kMaxVertices);
    poly.count = n;
    for (size_t i = 0; i < n; ++i) poly.vertices[i] = vertices[i];
    if (n >= 3) {
        Vec3d sum{0.0, 0.0, 0.0};
        const Vec3d& o = poly.vertices[0].position;
        for (size_t i = 1; i + 1 < n; ++i) {
            const Vec3d cr = cross(sub(poly.vertices[i].position, o), sub(poly.vertices[i + 1].position, o));
            for (int k = 0; k < 3; ++k) sum[k] += cr[k];
        }
        poly.area = 0.5 * length(sum);
    }
    return poly;
}

ClippedPolygon clipTriangleToBox(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& boxMin,
                                 const Vec3d& boxMax) {
    ClipVertex buf[2][kClipBufferVertices];
    size_t n = 3;
    buf[0][0] = {a, {1.0, 0.0, 0.0}};
    buf[0][1] = {b, {0.0, 1.0, 0.0}};
    buf[0][2] = {c, {0.0, 0.0, 1.0}};
    int cur = 0;
    for (int plane = 0; plane < 6 && n > 0; ++plane) {
        n = clipToBoxPlane(buf[cur], n, plane, boxMin, boxMax, buf[cur ^ 1]);
        cur ^= 1;
    }
    return finishClip(buf[cur], n);
}

bool cellOwnsPart(const ClippedPolygon& part, const Vec3d& boxMax) {
    if (!(part.area > 0.0)) return false;
    for (int a = 0; a < 3; ++a) {
        bool onUpperFace = true;
        for (size_t v = 0; v < part.count && onUpperFace; ++v)
            onUpperFace = part.vertices[v].position[size_t(a)] == boxMax[size_t(a)];
        if (onUpperFace) return false;
    }
    return true;
}

}  // namespace octex
