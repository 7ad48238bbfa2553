// Pinhole and orthographic cameras: primary rays, automatic framing, turntables.
//
// Conventions (DESIGN.md §12, formats/camera/SPEC.md). Positions are in the
// rendered (posed) scene's space, right-handed. The camera looks from
// `position` toward `target`; `up` need not be perpendicular to the view, only
// not parallel to it. The camera's basis (CameraBasis) is
//   forward = normalize(target - position)
//   right   = normalize(forward × up)
//   upward  = right × forward   (the component of `up` perpendicular to the view)
// The image is width × height pixels. An image point (x, y) is in pixel units:
// (0, 0) is the image's top-left corner, (width, height) its bottom-right one,
// pixel (i, j) covers [i, i+1] × [j, j+1] and has its centre at (i + ½, j + ½);
// x grows to the right, y downwards. The image's centre (width/2, height/2)
// looks along `forward`.
//  - Perspective (no orthoHeight): the vertical field of view is yfovDeg,
//    the horizontal one follows from the aspect width/height (square pixels).
//    Every ray starts at `position`.
//  - Orthographic (orthoHeight set): the image covers orthoHeight world units
//    vertically and orthoHeight·width/height horizontally on the plane through
//    `position` perpendicular to `forward`; every ray starts on that plane and
//    runs along `forward`. yfovDeg is ignored (but must still be valid).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "octex/mesh.h"
#include "octex/status.h"

namespace octex {

/// Limits Camera::validate() enforces on the image size, in pixels.
constexpr int kMaxCameraPixels = 32768;

/// The largest magnitude, on each axis, of a ray origin (Camera::validate) and
/// of a vertex (RenderScene::build). Rays are traced in float (Embree): its
/// ray-triangle test multiplies three coordinate differences, which stays
/// finite in float for coordinates up to about 1.1e12 (Embree itself refuses
/// rays past 1.8e18 and drops triangles past it).
constexpr double kMaxRenderCoordinate = 1e12;

/// The smallest yfov_deg and ortho_height Camera::validate() accepts, so the
/// image's half-extents (tan(yfov_deg/2) or ortho_height/2, times the aspect
/// width/height) are normal doubles and projectPoint() never divides by zero.
constexpr double kMinCameraExtent = 1e-300;

struct Camera {
    std::array<double, 3> position{{0, 0, 1}}, target{{0, 0, 0}}, up{{0, 1, 0}};
    double yfovDeg = 30.0;              ///< vertical field of view in degrees (perspective)
    int width = 1024, height = 1024;    ///< pixels
    std::optional<double> orthoHeight;  ///< world units: an orthographic camera when set

    /// InvalidArgument naming the field by its camera JSON key (position, target,
    /// up, yfov_deg, width, height, ortho_height) unless: every value is finite,
    /// position != target, up is not parallel to the view (the sine of the angle
    /// between them at least 1e-6, so up is non-zero too),
    /// kMinCameraExtent <= yfov_deg < 180, 1 <= width, height <= kMaxCameraPixels,
    /// ortho_height >= kMinCameraExtent when set, and every ray origin lies
    /// within kMaxRenderCoordinate on each axis (rayOriginExtent()): the position,
    /// and for an orthographic camera every point of its image rectangle.
    Status validate() const;

    bool orthographic() const { return orthoHeight.has_value(); }
};

/// The camera's orthonormal, right-handed frame (see the file comment).
struct CameraBasis {
    std::array<double, 3> forward, right, upward;
};

/// The basis of a camera. Precondition: camera.validate() is ok.
CameraBasis cameraBasis(const Camera& camera);

struct Ray {
    std::array<double, 3> origin, direction;  ///< direction of unit length
};

/// The largest magnitude, on any axis, of the origin of a ray through the image
/// (0 <= x <= width, 0 <= y <= height): the position's for a perspective camera,
/// the largest of the image rectangle's corners for an orthographic one. Its
/// finite values and non-parallel up must hold (validate() checks this range
/// after them); otherwise the result is meaningless.
double rayOriginExtent(const Camera& camera);

/// The ray through image point (x, y) in pixel units: (0, 0) the image's top-left corner, pixel
/// centres at half-integers, y growing downwards, x to the right (DESIGN.md §12). Perspective rays
/// start at the position; orthographic ones on the image plane through the position.
/// Points outside the image are allowed (they extrapolate). Precondition: camera.validate() is ok.
Ray primaryRay(const Camera& camera, double x, double y);

/// Where a world point lands in the image: the inverse of primaryRay().
struct ImagePoint {
    double x, y;   ///< pixel units, as primaryRay() takes them (may lie outside the image)
    double depth;  ///< distance along `forward` from the position (negative behind it)
};

/// The image point of `p`, or nothing when a perspective camera cannot see it
/// (depth <= 0: at or behind the position). Orthographic cameras project every
/// point, whatever its depth. Precondition: camera.validate() is ok.
std::optional<ImagePoint> projectPoint(const Camera& camera, const std::array<double, 3>& p);

/// A camera's basis and image extents computed once, for many rays or
/// projections (the renderer, painting): ray() is primaryRay() and project()
/// projectPoint(), bit for bit. Precondition: camera.validate() is ok; the
/// camera must outlive the frame.
class CameraFrame {
public:
    explicit CameraFrame(const Camera& camera);
    const Camera& camera() const { return m_camera; }
    const CameraBasis& basis() const { return m_basis; }
    Ray ray(double x, double y) const;
    std::optional<ImagePoint> project(const std::array<double, 3>& p) const;
    /// The width of one pixel across the view at `distance` from the camera:
    /// distance · 2·tan(yfov/2) / height for a perspective camera,
    /// ortho_height / height for an orthographic one.
    double pixelWidth(double distance) const;

private:
    const Camera& m_camera;
    CameraBasis m_basis;
    std::array<double, 2> m_half;  ///< the image's half-height and half-width on the unit plane (or ortho)
    double m_pixelSpread;          ///< a perspective pixel's width per unit of distance
};

enum class View { Front, Back, Left, Right, Top, Bottom, Iso };

/// "front", "back", "left", "right", "top", "bottom" or "iso" (lower case only);
/// InvalidArgument listing the names otherwise.
Result<View> parseView(const std::string& name);
/// The name parseView() takes.
const char* toString(View v);

/// The margin frameView() leaves: the bounding sphere's radius is scaled by this
/// before it is fitted into the image's narrower field of view.
constexpr double kFrameMargin = 1.1;

/// A perspective camera looking at the box's centre from the given side, far enough that the
/// box's bounding sphere fits the image with a small margin, width x height pixels.
/// front: from +z looking -z, up +y; back: from -z; right: from +x; left: from -x; top: from +y
/// looking down, up -z; bottom: from -y, up +z; iso: from direction (1, 1, 1), up +y.
///
/// Fit: with r the sphere's radius (half the box's diagonal) and a the half-angle of the
/// narrower field of view (vertical when width >= height), the distance from the centre is
/// kFrameMargin·r / sin(a), so the sphere grown by 10% touches the cone inscribed in the
/// image: every point of the box lands inside the image, at least about 10% of the half-size
/// from the narrow edges. An empty box frames the unit sphere at the origin; a box of zero
/// size a sphere of radius 1e-6·(1 + max |centre|). The result is valid when width, height
/// and yfovDeg are (validate() it when they come from the user).
Camera frameView(const Aabb& box, View view, int width, int height, double yfovDeg = 30.0);

/// `frames` cameras around the vertical axis through the box's centre (parallel to `start.up`),
/// the first one `start`, evenly spaced in angle, same distance and height.
/// Frame k is `start` rotated rigidly (position and target) by 2πk/frames about that axis,
/// counter-clockwise seen from the tip of `up`, so the model appears to spin clockwise.
/// Everything else (up, field of view, size, orthoHeight) is copied. frames < 1 gives none.
/// Precondition: start.validate() is ok and the box is not empty.
std::vector<Camera> turntable(const Camera& start, const Aabb& box, int frames);

}  // namespace octex
