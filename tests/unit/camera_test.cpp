// Cameras (lib/src/geometry/camera.cpp) and the camera JSON file (formats/camera/camera_json.cpp):
// ray geometry, framing and turntables as properties over random cameras, exact JSON round
// trips, and refusal of every kind of malformed file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "octex/camera.h"
#include "octex/camera_file.h"
#include "scratch_dir.h"

namespace {

using namespace octex;
using octex::test_support::ScratchDir;
using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalize(const Vec3& a) { return scale(a, 1 / length(a)); }
double angleBetween(const Vec3& a, const Vec3& b) { return std::atan2(length(cross(a, b)), dot(a, b)); }
void expectNear(const Vec3& a, const Vec3& b, double tol) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

Vec3 randomVec(std::mt19937& rng, double spread) {
    std::uniform_real_distribution<double> u(-spread, spread);
    return {u(rng), u(rng), u(rng)};
}

// A random valid camera: any position, target and up (not nearly parallel), size, fov.
Camera randomCamera(std::mt19937& rng, bool ortho) {
    std::uniform_real_distribution<double> fov(5, 120), h(0.1, 50);
    std::uniform_int_distribution<int> size(1, 3000);
    Camera c;
    do {
        c.position = randomVec(rng, 100);
        c.target = randomVec(rng, 100);
        c.up = randomVec(rng, 2);
    } while (length(sub(c.target, c.position)) < 1 || angleBetween(sub(c.target, c.position), c.up) < 0.1 ||
             angleBetween(sub(c.target, c.position), c.up) > kPi - 0.1);
    c.yfovDeg = fov(rng);
    c.width = size(rng);
    c.height = size(rng);
    if (ortho) c.orthoHeight = h(rng);
    return c;
}

// ---- Camera::validate ----

TEST(Camera, ValidateAcceptsTheDefaultAndRefusesEachBadFieldByName) {
    EXPECT_TRUE(Camera{}.validate());
    const double nan = std::nan(""), inf = HUGE_VAL;
    std::vector<std::pair<std::string, Camera>> bad;
    auto add_ = [&](const std::string& field, auto edit) {
        Camera c;
        edit(c);
        bad.emplace_back(field, c);
    };
    add_("position", [&](Camera& c) { c.position[1] = nan; });
    add_("position", [&](Camera& c) { c.position[0] = inf; });
    add_("target", [&](Camera& c) { c.target[2] = -inf; });
    add_("up", [&](Camera& c) { c.up[0] = nan; });
    add_("target equals position", [&](Camera& c) { c.target = c.position; });
    add_("up is the zero vector", [&](Camera& c) { c.up = {0, 0, 0}; });
    add_("parallel", [&](Camera& c) { c.up = {0, 0, 3}; });
    add_("parallel", [&](Camera& c) { c.up = {1e-9, 0, -1}; });
    add_("yfov_deg", [&](Camera& c) { c.yfovDeg = 0; });
    add_("yfov_deg", [&](Camera& c) { c.yfovDeg = 180; });
    add_("yfov_deg", [&](Camera& c) { c.yfovDeg = nan; });
    add_("yfov_deg", [&](Camera& c) { c.yfovDeg = -10; });
    add_("width", [&](Camera& c) { c.width = 0; });
    add_("width", [&](Camera& c) { c.width = kMaxCameraPixels + 1; });
    add_("height", [&](Camera& c) { c.height = -5; });
    add_("ortho_height", [&](Camera& c) { c.orthoHeight = 0.0; });
    add_("ortho_height", [&](Camera& c) { c.orthoHeight = -1.0; });
    add_("ortho_height", [&](Camera& c) { c.orthoHeight = inf; });
    add_("ortho_height", [&](Camera& c) { c.orthoHeight = nan; });
    for (const auto& [field, c] : bad) {
        const Status s = c.validate();
        ASSERT_FALSE(s) << field;
        EXPECT_EQ(s.code(), Errc::InvalidArgument);
        EXPECT_NE(s.message().find(field), std::string::npos) << s.message();
        EXPECT_EQ(s.message().find('\n'), std::string::npos);
    }
    Camera edge;
    edge.width = edge.height = kMaxCameraPixels;
    edge.yfovDeg = 179.9;
    EXPECT_TRUE(edge.validate());
}

// ---- primaryRay ----

TEST(Camera, CentreRayPointsAtTheTargetAndEveryRayIsUnitAndStartsAtThePosition) {
    std::mt19937 rng(1);
    for (int n = 0; n < 500; ++n) {
        const Camera c = randomCamera(rng, false);
        ASSERT_TRUE(c.validate());
        const Ray r = primaryRay(c, c.width / 2.0, c.height / 2.0);
        expectNear(r.origin, c.position, 0);
        expectNear(r.direction, normalize(sub(c.target, c.position)), 1e-12);
        std::uniform_real_distribution<double> px(-1, c.width + 1), py(-1, c.height + 1);
        const Ray any = primaryRay(c, px(rng), py(rng));
        EXPECT_NEAR(length(any.direction), 1.0, 1e-12);
        expectNear(any.origin, c.position, 0);
    }
}

TEST(Camera, EdgeRaysMakeHalfTheFieldOfViewWithTheAxis) {
    std::mt19937 rng(2);
    for (int n = 0; n < 500; ++n) {
        const Camera c = randomCamera(rng, false);
        const CameraBasis b = cameraBasis(c);
        const double w = c.width, h = c.height;
        const double halfY = c.yfovDeg * kPi / 360;
        const double halfX = std::atan(std::tan(halfY) * w / h);
        // The middle of the top edge: yfov/2 above the axis, in the plane of forward and upward.
        const Ray top = primaryRay(c, w / 2, 0), bottom = primaryRay(c, w / 2, h);
        EXPECT_NEAR(angleBetween(top.direction, b.forward), halfY, 1e-12);
        EXPECT_NEAR(angleBetween(bottom.direction, b.forward), halfY, 1e-12);
        EXPECT_GT(dot(top.direction, b.upward), 0);
        EXPECT_LT(dot(bottom.direction, b.upward), 0);
        EXPECT_NEAR(dot(top.direction, b.right), 0, 1e-12);
        // The middle of the left and right edges: the horizontal field of view from the aspect.
        const Ray left = primaryRay(c, 0, h / 2), right = primaryRay(c, w, h / 2);
        EXPECT_NEAR(angleBetween(left.direction, b.forward), halfX, 1e-12);
        EXPECT_NEAR(angleBetween(right.direction, b.forward), halfX, 1e-12);
        EXPECT_LT(dot(left.direction, b.right), 0);
        EXPECT_GT(dot(right.direction, b.right), 0);
        // The corner rays: both tangents at once.
        const Ray corner = primaryRay(c, 0, 0);
        const double fwd = dot(corner.direction, b.forward);
        EXPECT_NEAR(dot(corner.direction, b.upward) / fwd, std::tan(halfY), 1e-9);
        EXPECT_NEAR(dot(corner.direction, b.right) / fwd, -std::tan(halfX), 1e-9);
    }
}

TEST(Camera, BasisIsRightHandedOrthonormalAndXGrowsRightYDown) {
    Camera c;  // at +z looking at the origin, up +y: right is +x
    const CameraBasis b = cameraBasis(c);
    expectNear(b.forward, {0, 0, -1}, 0);
    expectNear(b.right, {1, 0, 0}, 0);
    expectNear(b.upward, {0, 1, 0}, 0);
    EXPECT_GT(primaryRay(c, c.width - 0.5, c.height / 2.0).direction[0], 0);
    EXPECT_GT(primaryRay(c, c.width / 2.0, 0.5).direction[1], 0);  // row 0 is the top
    std::mt19937 rng(3);
    for (int n = 0; n < 200; ++n) {
        const CameraBasis r = cameraBasis(randomCamera(rng, n % 2 == 0));
        EXPECT_NEAR(length(r.forward), 1, 1e-12);
        EXPECT_NEAR(length(r.right), 1, 1e-12);
        EXPECT_NEAR(length(r.upward), 1, 1e-12);
        EXPECT_NEAR(dot(r.forward, r.right), 0, 1e-12);
        EXPECT_NEAR(dot(r.forward, r.upward), 0, 1e-12);
        expectNear(cross(r.right, r.upward), scale(r.forward, -1), 1e-12);  // right × up = backward
    }
}

TEST(Camera, OrthographicRaysAreParallelAndSpanOrthoHeight) {
    std::mt19937 rng(4);
    for (int n = 0; n < 500; ++n) {
        const Camera c = randomCamera(rng, true);
        ASSERT_TRUE(c.validate());
        const CameraBasis b = cameraBasis(c);
        const double w = c.width, h = c.height;
        const Ray centre = primaryRay(c, w / 2, h / 2);
        expectNear(centre.origin, c.position, 1e-12 * (1 + length(c.position)));
        std::uniform_real_distribution<double> px(0, w), py(0, h);
        for (int k = 0; k < 4; ++k) {
            const Ray r = primaryRay(c, px(rng), py(rng));
            expectNear(r.direction, b.forward, 0);
            EXPECT_NEAR(dot(sub(r.origin, c.position), b.forward), 0, 1e-9);  // on the image plane
        }
        const double tol = 1e-9 * (1 + length(c.position));
        const Vec3 vertical = sub(primaryRay(c, w / 2, 0).origin, primaryRay(c, w / 2, h).origin);
        expectNear(vertical, scale(b.upward, *c.orthoHeight), tol);
        const Vec3 horizontal = sub(primaryRay(c, w, h / 2).origin, primaryRay(c, 0, h / 2).origin);
        expectNear(horizontal, scale(b.right, *c.orthoHeight * w / h), tol);
    }
}

TEST(Camera, ProjectPointInvertsPrimaryRay) {
    std::mt19937 rng(5);
    for (int n = 0; n < 1000; ++n) {
        const Camera c = randomCamera(rng, n % 3 == 0);
        std::uniform_real_distribution<double> px(-2, c.width + 2), py(-2, c.height + 2), t(0.5, 300);
        const double x = px(rng), y = py(rng), along = t(rng);
        const Ray r = primaryRay(c, x, y);
        const auto p = projectPoint(c, add(r.origin, scale(r.direction, along)));
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(p->x, x, 1e-7 * (1 + c.width));
        EXPECT_NEAR(p->y, y, 1e-7 * (1 + c.height));
        EXPECT_NEAR(p->depth, along * dot(r.direction, cameraBasis(c).forward), 1e-9 * along);
    }
    Camera c;
    EXPECT_FALSE(projectPoint(c, {0, 0, 2}).has_value());    // behind a perspective camera
    EXPECT_FALSE(projectPoint(c, {0.3, 0, 1}).has_value());  // in its plane
    c.orthoHeight = 2.0;
    ASSERT_TRUE(projectPoint(c, {0, 0, 2}).has_value());  // an orthographic one sees everything
    EXPECT_LT(projectPoint(c, {0, 0, 2})->depth, 0);
}

// ---- views and framing ----

TEST(Camera, ParseViewAcceptsEachNameAndListsThemOtherwise) {
    for (View v : {View::Front, View::Back, View::Left, View::Right, View::Top, View::Bottom, View::Iso}) {
        const Result<View> r = parseView(toString(v));
        ASSERT_TRUE(r.isOk());
        EXPECT_EQ(*r, v);
    }
    for (const char* bad : {"", "Front", "side", "iso ", "persp"}) {
        const Result<View> r = parseView(bad);
        ASSERT_FALSE(r.isOk()) << bad;
        EXPECT_EQ(r.status().code(), Errc::InvalidArgument);
        for (const char* name : {"front", "back", "left", "right", "top", "bottom", "iso"})
            EXPECT_NE(r.status().message().find(name), std::string::npos) << r.status().message();
    }
}

Aabb boxOf(const Vec3& lo, const Vec3& hi) {
    Aabb b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

TEST(Camera, FrameViewPutsEveryBoxCornerInsideTheImage) {
    const std::vector<std::pair<int, int>> sizes{{1024, 1024}, {1920, 1080}, {1080, 1920},
                                                 {300, 50},    {50, 300},    {1, 1}};
    std::mt19937 rng(6);
    std::vector<Aabb> boxes{boxOf({-1, -1, -1}, {1, 1, 1}), boxOf({10, 0, 0}, {10.01, 5, 0}),  // a thin strip
                            boxOf({0, 0, 0}, {0, 0, 0}), Aabb{}};
    for (int n = 0; n < 10; ++n) {
        const Vec3 a = randomVec(rng, 1000), e = randomVec(rng, 50);
        boxes.push_back(boxOf(a, add(a, e)));
    }
    for (const Aabb& box : boxes) {
        for (View v : {View::Front, View::Back, View::Left, View::Right, View::Top, View::Bottom, View::Iso}) {
            for (auto [w, h] : sizes) {
                for (double fov : {30.0, 60.0, 5.0}) {
                    const Camera c = frameView(box, v, w, h, fov);
                    ASSERT_TRUE(c.validate()) << c.validate().message();
                    EXPECT_EQ(c.width, w);
                    EXPECT_EQ(c.height, h);
                    EXPECT_EQ(c.yfovDeg, fov);
                    EXPECT_FALSE(c.orthographic());
                    if (box.empty()) continue;
                    for (int corner = 0; corner < 8; ++corner) {
                        const Vec3 p{(corner & 1) ? box.max[0] : box.min[0], (corner & 2) ? box.max[1] : box.min[1],
                                     (corner & 4) ? box.max[2] : box.min[2]};
                        const auto q = projectPoint(c, p);
                        ASSERT_TRUE(q.has_value()) << toString(v);
                        EXPECT_GT(q->x, 0) << toString(v) << " " << w << "x" << h;
                        EXPECT_LT(q->x, w) << toString(v) << " " << w << "x" << h;
                        EXPECT_GT(q->y, 0) << toString(v) << " " << w << "x" << h;
                        EXPECT_LT(q->y, h) << toString(v) << " " << w << "x" << h;
                    }
                }
            }
        }
    }
}

TEST(Camera, FrameViewLooksFromTheDocumentedSideAndFillsMostOfTheImage) {
    const Aabb box = boxOf({-2, 3, 5}, {4, 5, 6});
    const Vec3 centre{1, 4, 5.5};
    struct Expect {
        View view;
        Vec3 from, up;
    };
    const double s = 1 / std::sqrt(3.0);
    for (const Expect& e : {Expect{View::Front, {0, 0, 1}, {0, 1, 0}}, Expect{View::Back, {0, 0, -1}, {0, 1, 0}},
                            Expect{View::Right, {1, 0, 0}, {0, 1, 0}}, Expect{View::Left, {-1, 0, 0}, {0, 1, 0}},
                            Expect{View::Top, {0, 1, 0}, {0, 0, -1}}, Expect{View::Bottom, {0, -1, 0}, {0, 0, 1}},
                            Expect{View::Iso, {s, s, s}, {0, 1, 0}}}) {
        for (auto [w, h] : std::vector<std::pair<int, int>>{{800, 800}, {1600, 400}, {400, 1600}}) {
            const Camera c = frameView(box, e.view, w, h);
            expectNear(c.target, centre, 1e-12);
            expectNear(normalize(sub(c.position, c.target)), e.from, 1e-12);
            expectNear(c.up, e.up, 0);
            // The bounding sphere spans about 90% of the narrower side: sample it densely.
            const double radius = length(box.extent()) / 2;
            const bool wide = w >= h;
            double reach = 0;
            std::mt19937 rng(7);
            std::normal_distribution<double> g;
            for (int k = 0; k < 20000; ++k) {
                const Vec3 p = add(centre, scale(normalize({g(rng), g(rng), g(rng)}), radius));
                const auto q = projectPoint(c, p);
                ASSERT_TRUE(q.has_value());
                const double off = wide ? std::abs(q->y - h / 2.0) / (h / 2.0) : std::abs(q->x - w / 2.0) / (w / 2.0);
                reach = std::max(reach, off);
            }
            EXPECT_GT(reach, 0.85) << toString(e.view);
            EXPECT_LT(reach, 0.95) << toString(e.view);
        }
    }
}

// ---- turntable ----

TEST(Camera, TurntableFramesKeepDistanceAndHeightAndStepEvenly) {
    std::mt19937 rng(8);
    for (int n = 0; n < 60; ++n) {
        const Vec3 lo = randomVec(rng, 20);
        const Aabb box = boxOf(lo, add(lo, randomVec(rng, 5)));
        Camera start = n % 2 ? frameView(box, View(n % 7), 640, 480) : randomCamera(rng, n % 4 == 0);
        const int frames = 1 + n % 13;
        const std::vector<Camera> t = turntable(start, box, frames);
        ASSERT_EQ(t.size(), size_t(frames));
        EXPECT_EQ(cameraJson(t[0]), cameraJson(start));  // the first one is start, exactly
        const Vec3 centre = scale(add(box.min, box.max), 0.5);
        const Vec3 axis = normalize(start.up);
        auto height = [&](const Vec3& p) { return dot(sub(p, centre), axis); };
        auto radial = [&](const Vec3& p) { return sub(sub(p, centre), scale(axis, height(p))); };
        const double tol = 1e-9 * (1 + length(sub(start.position, centre)));
        const double step = 2 * kPi / frames;
        for (int k = 0; k < frames; ++k) {
            const Camera& c = t[size_t(k)];
            ASSERT_TRUE(c.validate());
            EXPECT_EQ(c.up, start.up);
            EXPECT_EQ(c.width, start.width);
            EXPECT_EQ(c.orthoHeight, start.orthoHeight);
            EXPECT_NEAR(height(c.position), height(start.position), tol);
            EXPECT_NEAR(length(radial(c.position)), length(radial(start.position)), tol);
            EXPECT_NEAR(length(sub(c.position, c.target)), length(sub(start.position, start.target)), tol);
            // Counter-clockwise about up by 2π/frames from the previous frame.
            const Camera& prev = t[size_t((k + frames - 1) % frames)];
            const Vec3 a = radial(prev.position), b = radial(c.position);
            if (frames > 1 && length(a) > 1e-6) {
                const double signedAngle = std::atan2(dot(cross(a, b), axis), dot(a, b));
                if (frames == 2) {
                    EXPECT_NEAR(std::abs(signedAngle), kPi, 1e-9);  // ±π: either sign
                } else {
                    EXPECT_NEAR(signedAngle, step, 1e-9);
                }
            }
        }
    }
    EXPECT_TRUE(turntable(Camera{}, boxOf({-1, -1, -1}, {1, 1, 1}), 0).empty());
    EXPECT_TRUE(turntable(Camera{}, boxOf({-1, -1, -1}, {1, 1, 1}), -3).empty());
}

// ---- camera JSON ----

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool identical(const Camera& a, const Camera& b) {
    for (int i = 0; i < 3; ++i)
        if (!sameBits(a.position[i], b.position[i]) || !sameBits(a.target[i], b.target[i]) ||
            !sameBits(a.up[i], b.up[i]))
            return false;
    if (a.orthoHeight.has_value() != b.orthoHeight.has_value()) return false;
    if (a.orthoHeight && !sameBits(*a.orthoHeight, *b.orthoHeight)) return false;
    return sameBits(a.yfovDeg, b.yfovDeg) && a.width == b.width && a.height == b.height;
}

// A double with all 52 mantissa bits random, either sign, magnitude 2^-80 to 2^maxExponent.
double wildDouble(std::mt19937_64& rng, int maxExponent = 80) {
    const double mantissa = 1 + double(rng() >> 12) / double(uint64_t(1) << 52);
    const int exponent = int(rng() % uint64_t(maxExponent + 81)) - 80;
    return (rng() & 1 ? -1 : 1) * std::ldexp(mantissa, exponent);
}

TEST(CameraJson, RoundTripsEveryDoubleExactlyAndCanonically) {
    std::mt19937 rng(9);
    std::mt19937_64 rng64(10);
    int checked = 0;
    for (int n = 0; n < 3000; ++n) {
        Camera c = randomCamera(rng, n % 2 == 0);
        if (n % 3 == 0) {
            // Positions stay within kMaxRenderCoordinate (2^39 < 1e12); target and up may be anything.
            c.position = {wildDouble(rng64, 38), wildDouble(rng64, 38), wildDouble(rng64, 38)};
            c.target = {wildDouble(rng64), wildDouble(rng64), wildDouble(rng64)};
            c.up = {wildDouble(rng64), wildDouble(rng64), wildDouble(rng64)};
            if (!c.validate()) continue;  // up parallel to the view: not a camera
        }
        const std::string text = cameraJson(c);
        const Result<Camera> back = parseCamera(text, "cam.json");
        ASSERT_TRUE(back.isOk()) << back.status().message() << "\n" << text;
        EXPECT_TRUE(identical(*back, c)) << text;
        EXPECT_EQ(cameraJson(*back), text);
        ++checked;
    }
    EXPECT_GT(checked, 2800);  // a few wild ones have up nearly parallel to the view
    // The extremes: subnormals, the range's ends, negative zero.
    Camera x;
    x.position = {5e-324, -0.0, kMaxRenderCoordinate / 2};
    x.target = {-2.2250738585072014e-308, 0.0, -1.0};
    x.up = {1e-300, 1e-300, 0};
    for (double h : {kMinCameraExtent, kMaxRenderCoordinate, 0.1, 1.0 / 3}) {
        x.orthoHeight = h;
        ASSERT_TRUE(x.validate()) << x.validate().message();
        const Result<Camera> back = parseCamera(cameraJson(x), "cam.json");
        ASSERT_TRUE(back.isOk()) << back.status().message();
        EXPECT_TRUE(identical(*back, x)) << cameraJson(x);
    }
    Camera c;
    c.orthoHeight = 2.5;
    EXPECT_EQ(cameraJson(c),
              "{\n  \"height\": 1024,\n  \"ortho_height\": 2.5,\n  \"position\": [0.0, 0.0, 1.0],\n"
              "  \"target\": [0.0, 0.0, 0.0],\n  \"up\": [0.0, 1.0, 0.0],\n  \"width\": 1024,\n"
              "  \"yfov_deg\": 30.0\n}\n");
}

TEST(CameraJson, AcceptsAnyKeyOrderWhitespaceAndIntegralNumbers) {
    const Result<Camera> r = parseCamera(
        "\xEF\xBB\xBF{ \"yfov_deg\": 45, \"width\": 1.92e3, \"height\": 1080.0,\n"
        "\"up\": [0, 0, 1], \"target\": [1, 2, 3], \"position\": [-4, 5.5, 6e1] }",
        "cam.json");
    ASSERT_TRUE(r.isOk()) << r.status().message();
    EXPECT_EQ(r->width, 1920);
    EXPECT_EQ(r->height, 1080);
    EXPECT_EQ(r->yfovDeg, 45.0);
    EXPECT_EQ(r->position, (Vec3{-4, 5.5, 60}));
    EXPECT_EQ(r->target, (Vec3{1, 2, 3}));
    EXPECT_EQ(r->up, (Vec3{0, 0, 1}));
    EXPECT_FALSE(r->orthographic());
}

void expectRefused(const std::string& text, const std::string& why) {
    const Result<Camera> r = parseCamera(text, "shot 12/cam.json");
    ASSERT_FALSE(r.isOk()) << why << ": accepted " << text;
    EXPECT_EQ(r.status().code(), Errc::InvalidData) << why;
    const std::string m = r.status().message();
    EXPECT_EQ(m.rfind("shot 12/cam.json: ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << why << ": " << m;
    EXPECT_LT(m.size(), 300u) << m;
}

// A valid camera object with one member replaced (or removed when value is empty).
std::string withMember(const std::string& key, const std::string& value) {
    std::vector<std::pair<std::string, std::string>> members{{"position", "[0, 0, 5]"}, {"target", "[0, 0, 0]"},
                                                             {"up", "[0, 1, 0]"},       {"yfov_deg", "30"},
                                                             {"width", "64"},           {"height", "48"}};
    bool found = false;
    for (auto& m : members)
        if (m.first == key) m.second = value, found = true;
    if (!found) members.emplace_back(key, value);
    std::string s = "{";
    for (const auto& m : members) {
        if (m.second.empty()) continue;
        if (s.size() > 1) s += ", ";
        s += "\"" + m.first + "\": " + m.second;
    }
    return s + "}";
}

TEST(CameraJson, RefusesEveryMalformedFileWithOneLine) {
    ASSERT_TRUE(parseCamera(withMember("width", "64"), "x").isOk());
    ASSERT_TRUE(parseCamera(withMember("ortho_height", "3"), "x").isOk());

    // Every truncation of a canonical file.
    Camera o;
    o.orthoHeight = 1.25;
    const std::string full = cameraJson(o);
    for (size_t n = 0; n + 1 < full.size(); ++n) expectRefused(full.substr(0, n), "truncated at " + std::to_string(n));

    expectRefused("", "empty");
    expectRefused("   \n", "blank");
    expectRefused("[1, 2, 3]", "an array");
    expectRefused("\"camera\"", "a string");
    expectRefused("null", "null");
    expectRefused(full + "}", "trailing bytes");
    expectRefused(full + "{}", "two objects");
    expectRefused("{\"position\": [0, 0, 5], /* c */ \"target\": [0, 0, 0]}", "a comment");
    expectRefused(std::string("{\"pos\xff\": 1}"), "a key that is not UTF-8");
    expectRefused(std::string(100000, '[') + std::string(100000, ']'), "deep nesting");
    expectRefused(withMember("position", std::string(50000, '[') + std::string(50000, ']')), "deep member");

    for (const char* key : {"position", "target", "up", "yfov_deg", "width", "height"})
        expectRefused(withMember(key, ""), std::string("missing ") + key);
    expectRefused(withMember("fov", "30"), "unknown key");
    expectRefused(withMember("version", "1"), "unknown key");
    expectRefused(withMember("extras", "{}"), "unknown key");
    expectRefused("{\"width\": 64, " + withMember("width", "64").substr(1), "a repeated key");

    for (const char* key : {"position", "target", "up"}) {
        for (const char* v : {"\"0 0 5\"", "[0, 5]", "[0, 0, 5, 1]", "[]", "[0, \"0\", 5]", "[0, null, 5]",
                              "[0, true, 5]", "[[0], 0, 5]", "{\"x\": 0}", "5", "null", "[0, 0, 1e400]", "[0, NaN, 1]",
                              "[0, Infinity, 1]", "[0, -Infinity, 1]", "[0, nan, 1]"})
            expectRefused(withMember(key, v), std::string(key) + " = " + v);
    }
    for (const char* key : {"width", "height"}) {
        for (const char* v : {"0", "-1", "32769", "1e10", "64.5", "\"64\"", "true", "null", "[64]", "1e400", "NaN"})
            expectRefused(withMember(key, v), std::string(key) + " = " + v);
    }
    for (const char* v : {"0", "180", "-30", "360", "\"30\"", "null", "[30]", "1e400", "NaN", "Infinity"})
        expectRefused(withMember("yfov_deg", v), std::string("yfov_deg = ") + v);
    for (const char* v : {"0", "-2", "null", "\"2\"", "false", "[2]", "1e400", "NaN"})
        expectRefused(withMember("ortho_height", v), std::string("ortho_height = ") + v);

    expectRefused(withMember("up", "[0, 0, 0]"), "zero up");
    expectRefused(withMember("up", "[0, 0, -2]"), "up along the view");
    expectRefused(withMember("target", "[0, 0, 5]"), "target at the position");
    expectRefused(
        "{\"position\": [1.7e308, 0, 0], \"target\": [-1.7e308, 0, 0], \"up\": [0, 1, 0], "
        "\"yfov_deg\": 30, \"width\": 64, \"height\": 48}",
        "target - position overflows");
}

TEST(CameraJson, ErrorMessagesNameTheKey) {
    auto message = [](const std::string& text) { return parseCamera(text, "c.json").status().message(); };
    EXPECT_NE(message(withMember("width", "64.5")).find("\"width\""), std::string::npos);
    EXPECT_NE(message(withMember("up", "[0, 1]")).find("\"up\""), std::string::npos);
    EXPECT_NE(message(withMember("yfov_deg", "200")).find("yfov_deg"), std::string::npos);
    EXPECT_NE(message(withMember("yfov_deg", "")).find("missing key \"yfov_deg\""), std::string::npos);
    EXPECT_NE(message(withMember("zoom", "2")).find("unknown key \"zoom\""), std::string::npos);
    EXPECT_NE(message("{\"width\": 64, " + withMember("width", "64").substr(1)).find("\"width\" appears more"),
              std::string::npos);
}

TEST(CameraJson, WriteThenReadAndFileErrors) {
    ScratchDir dir("camera");
    std::mt19937 rng(11);
    const Camera c = randomCamera(rng, true);
    const std::string path = dir.file("cam.json");
    ASSERT_TRUE(writeCamera(c, path));
    const Result<Camera> back = readCamera(path);
    ASSERT_TRUE(back.isOk()) << back.status().message();
    EXPECT_TRUE(identical(*back, c));
    EXPECT_EQ(dir.entries(), std::set<std::string>{"cam.json"});  // no temporary file left

    // Overwriting replaces the file whole.
    const Camera d = randomCamera(rng, false);
    ASSERT_TRUE(writeCamera(d, path));
    EXPECT_TRUE(identical(*readCamera(path), d));

    const Result<Camera> missing = readCamera(dir.file("none.json"));
    ASSERT_FALSE(missing.isOk());
    EXPECT_EQ(missing.status().code(), Errc::Io);
    EXPECT_EQ(missing.status().message().rfind(dir.file("none.json"), 0), 0u);
    EXPECT_EQ(readCamera(dir.path).status().code(), Errc::Io);

    {
        std::ofstream big(dir.file("big.json"), std::ios::binary);
        big << std::string(kMaxCameraFileBytes + 10, ' ');
    }
    const Result<Camera> tooBig = readCamera(dir.file("big.json"));
    ASSERT_FALSE(tooBig.isOk());
    EXPECT_EQ(tooBig.status().code(), Errc::InvalidData);

    {
        std::ofstream bad(dir.file("bad.json"), std::ios::binary);
        bad << "{\"position\": [0, 0, 1]";
    }
    EXPECT_EQ(readCamera(dir.file("bad.json")).status().code(), Errc::InvalidData);

    Camera invalid;
    invalid.width = 0;
    const Status s = writeCamera(invalid, dir.file("invalid.json"));
    EXPECT_EQ(s.code(), Errc::InvalidArgument);
    EXPECT_EQ(writeCamera(c, dir.file("no/such/dir/cam.json")).code(), Errc::Io);
    EXPECT_EQ(writeCamera(c, dir.path).code(), Errc::Io);
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"cam.json", "big.json", "bad.json"}));
}

}  // namespace
