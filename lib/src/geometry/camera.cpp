#include "octex/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "octex/vec3.h"

namespace octex {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The smallest sine of the angle between up and the view that validate() accepts.
constexpr double kMinUpSine = 1e-6;

Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d scale(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3d normalize(const Vec3d& a) { return scale(a, 1.0 / length(a)); }
// a / |a| for any finite non-zero a: scaled by its largest component first, so that
// neither tiny nor huge components underflow or overflow.
Vec3d unit(const Vec3d& a) {
    return normalize(scale(a, 1.0 / std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])})));
}

double largestMagnitude(const Vec3d& a) { return std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])}); }

// A number in a message: %g, so 1e300 stays short.
std::string shortNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// Half the image's extent on the plane at unit distance (perspective) or in world units
// (orthographic): vertical, then horizontal.
std::array<double, 2> halfExtent(const Camera& c) {
    const double halfHeight = c.orthoHeight ? *c.orthoHeight / 2 : std::tan(c.yfovDeg * kPi / 360.0);
    return {halfHeight, halfHeight * c.width / c.height};
}

// p rotated by `angle` radians about the unit axis `k` through `centre` (Rodrigues).
Vec3d rotateAbout(const Vec3d& p, const Vec3d& centre, const Vec3d& k, double angle) {
    const Vec3d v = sub(p, centre);
    const double c = std::cos(angle), s = std::sin(angle);
    const Vec3d r = add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
    return add(centre, r);
}

}  // namespace

Status Camera::validate() const {
    if (!isFinite(position)) return invalidArgument("position is not finite");
    if (!isFinite(target)) return invalidArgument("target is not finite");
    if (!isFinite(up)) return invalidArgument("up is not finite");
    const Vec3d view = sub(target, position);
    if (!isFinite(view)) return invalidArgument("target - position overflows");
    if (view == Vec3d{0, 0, 0}) return invalidArgument("target equals position");
    if (up == Vec3d{0, 0, 0}) return invalidArgument("up is the zero vector");
    if (!(length(cross(unit(view), unit(up))) >= kMinUpSine))
        return invalidArgument("up is parallel to the view direction (target - position)");
    if (!(yfovDeg >= kMinCameraExtent && yfovDeg < 180))
        return invalidArgument("yfov_deg " + shortNumber(yfovDeg) + " is outside [" + shortNumber(kMinCameraExtent) +
                               ", 180)");
    if (width < 1 || width > kMaxCameraPixels)
        return invalidArgument("width " + std::to_string(width) + " is outside [1, " +
                               std::to_string(kMaxCameraPixels) + "]");
    if (height < 1 || height > kMaxCameraPixels)
        return invalidArgument("height " + std::to_string(height) + " is outside [1, " +
                               std::to_string(kMaxCameraPixels) + "]");
    if (orthoHeight && !(std::isfinite(*orthoHeight) && *orthoHeight > 0))
        return invalidArgument("ortho_height is not a finite number > 0");
    if (orthoHeight && *orthoHeight < kMinCameraExtent)
        return invalidArgument("ortho_height " + shortNumber(*orthoHeight) + " is below " +
                               shortNumber(kMinCameraExtent));
    const std::string beyond =
        " on an axis, beyond " + shortNumber(kMaxRenderCoordinate) + ": float rays cannot start there";
    if (largestMagnitude(position) > kMaxRenderCoordinate)
        return invalidArgument("position reaches " + shortNumber(largestMagnitude(position)) + beyond);
    if (rayOriginExtent(*this) > kMaxRenderCoordinate)
        return invalidArgument("ortho_height " + shortNumber(*orthoHeight) + " puts the image plane at " +
                               shortNumber(rayOriginExtent(*this)) + beyond);
    return Status::ok();
}

double rayOriginExtent(const Camera& camera) {
    if (!camera.orthoHeight) return largestMagnitude(camera.position);
    const CameraBasis b = cameraBasis(camera);
    const auto half = halfExtent(camera);
    if (!std::isfinite(half[1])) return HUGE_VAL;  // a huge ortho_height times a wide aspect
    double extent = 0;
    for (const double sx : {-half[1], half[1]})
        for (const double sy : {-half[0], half[0]})
            extent =
                std::max(extent, largestMagnitude(add(camera.position, add(scale(b.right, sx), scale(b.upward, sy)))));
    return extent;
}

CameraBasis cameraBasis(const Camera& camera) {
    CameraBasis b;
    b.forward = unit(sub(camera.target, camera.position));
    b.right = normalize(cross(b.forward, unit(camera.up)));
    b.upward = cross(b.right, b.forward);
    return b;
}

CameraFrame::CameraFrame(const Camera& camera)
    : m_camera(camera),
      m_basis(cameraBasis(camera)),
      m_half(halfExtent(camera)),
      m_pixelSpread(2.0 * std::tan(camera.yfovDeg * (kPi / 360.0)) / camera.height) {}

Ray CameraFrame::ray(double x, double y) const {
    const double sx = (2 * x / m_camera.width - 1) * m_half[1];
    const double sy = (1 - 2 * y / m_camera.height) * m_half[0];
    const Vec3d offset = add(scale(m_basis.right, sx), scale(m_basis.upward, sy));
    if (m_camera.orthoHeight) return {add(m_camera.position, offset), m_basis.forward};
    return {m_camera.position, normalize(add(m_basis.forward, offset))};
}

std::optional<ImagePoint> CameraFrame::project(const std::array<double, 3>& p) const {
    const Vec3d v = sub(p, m_camera.position);
    const double depth = dot(v, m_basis.forward);
    double sx = dot(v, m_basis.right), sy = dot(v, m_basis.upward);
    if (!m_camera.orthoHeight) {
        if (!(depth > 0)) return std::nullopt;
        sx /= depth;
        sy /= depth;
    }
    return ImagePoint{(sx / m_half[1] + 1) * m_camera.width / 2, (1 - sy / m_half[0]) * m_camera.height / 2, depth};
}

double CameraFrame::pixelWidth(double distance) const {
    if (m_camera.orthoHeight) return *m_camera.orthoHeight / m_camera.height;
    return m_pixelSpread * distance;
}

Ray primaryRay(const Camera& camera, double x, double y) { return CameraFrame(camera).ray(x, y); }

std::optional<ImagePoint> projectPoint(const Camera& camera, const std::array<double, 3>& p) {
    return CameraFrame(camera).project(p);
}

Result<View> parseView(const std::string& name) {
    for (View v : {View::Front, View::Back, View::Left, View::Right, View::Top, View::Bottom, View::Iso})
        if (name == toString(v)) return v;
    return invalidArgument("unknown view '" + name + "' (front, back, left, right, top, bottom or iso)");
}

const char* toString(View v) {
    switch (v) {
        case View::Front: return "front";
        case View::Back: return "back";
        case View::Left: return "left";
        case View::Right: return "right";
        case View::Top: return "top";
        case View::Bottom: return "bottom";
        case View::Iso: return "iso";
    }
    return "?";
}

Camera frameView(const Aabb& box, View view, int width, int height, double yfovDeg) {
    Vec3d centre{0, 0, 0};
    double radius = 1.0;
    if (!box.empty()) {
        const Vec3d e = box.extent();
        centre = scale(add(box.min, box.max), 0.5);
        const double largest = std::max({std::abs(centre[0]), std::abs(centre[1]), std::abs(centre[2])});
        radius = std::max(length(e) / 2, 1e-6 * (1 + largest));
    }
    Vec3d dir{0, 0, 1}, up{0, 1, 0};
    switch (view) {
        case View::Front: break;
        case View::Back: dir = {0, 0, -1}; break;
        case View::Right: dir = {1, 0, 0}; break;
        case View::Left: dir = {-1, 0, 0}; break;
        case View::Top: dir = {0, 1, 0}, up = {0, 0, -1}; break;
        case View::Bottom: dir = {0, -1, 0}, up = {0, 0, 1}; break;
        case View::Iso: dir = normalize({1, 1, 1}); break;
    }
    Camera c;
    c.width = width;
    c.height = height;
    c.yfovDeg = yfovDeg;
    const double tanHalfY = std::tan(yfovDeg * kPi / 360.0);
    const double tanHalf = width >= height ? tanHalfY : tanHalfY * width / height;
    const double sinHalf = tanHalf / std::sqrt(1 + tanHalf * tanHalf);
    const double distance = kFrameMargin * radius / sinHalf;
    c.target = centre;
    c.position = add(centre, scale(dir, distance));
    c.up = up;
    return c;
}

std::vector<Camera> turntable(const Camera& start, const Aabb& box, int frames) {
    std::vector<Camera> out;
    if (frames < 1) return out;
    out.reserve(static_cast<size_t>(frames));
    const Vec3d centre = scale(add(box.min, box.max), 0.5);
    const Vec3d axis = normalize(start.up);
    out.push_back(start);
    for (int k = 1; k < frames; ++k) {
        const double angle = 2 * kPi * k / frames;
        Camera c = start;
        c.position = rotateAbout(start.position, centre, axis, angle);
        c.target = rotateAbout(start.target, centre, axis, angle);
        out.push_back(c);
    }
    return out;
}

}  // namespace octex
