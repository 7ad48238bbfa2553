#include "octex/sample_asset.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace octex {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Vec3 = std::array<double, 3>;
using Vec2 = std::array<double, 2>;

/// One box face: its outward normal axis and the (tangent, bitangent) frame of
/// its island, tangent to the right and bitangent up in the image, T x B = N.
struct Face {
    int nAxis, nSign;
    int tAxis, tSign;
    int bAxis, bSign;
};

// Island order: +y, -y, +z, -z, +x, -x (rows of two in the atlas).
constexpr std::array<Face, kSampleAssetIslandCount> kFaces{{
    {1, +1, 0, +1, 2, -1},  // +y: x right, -z up
    {1, -1, 0, +1, 2, +1},  // -y: x right, +z up
    {2, +1, 0, +1, 1, +1},  // +z: x right, y up
    {2, -1, 0, -1, 1, +1},  // -z: -x right, y up
    {0, +1, 2, -1, 1, +1},  // +x: -z right, y up
    {0, -1, 2, +1, 1, +1},  // -x: z right, y up
}};

double outerHalfExtent(int axis) {
    return kSampleAssetInnerHalfExtents[static_cast<size_t>(axis)] + kSampleAssetRadius;
}

/// The atlas: island rectangles and the one scale (UV units per model unit).
struct Layout {
    std::array<UvRect, kSampleAssetIslandCount> rects;
    double scale = 0;
};

Layout computeLayout() {
    const double pad = kSampleAssetPaddingUv;
    const int rows = kSampleAssetIslandCount / 2;
    // Width and height of each face's rectangle in model units.
    std::array<double, kSampleAssetIslandCount> w{}, h{};
    for (size_t f = 0; f < kFaces.size(); ++f) {
        w[f] = 2.0 * outerHalfExtent(kFaces[f].tAxis);
        h[f] = 2.0 * outerHalfExtent(kFaces[f].bAxis);
    }
    double widest = 0, totalHeight = 0;
    for (int r = 0; r < rows; ++r) {
        size_t a = static_cast<size_t>(2 * r), b = a + 1;
        widest = std::max(widest, w[a] + w[b]);
        totalHeight += std::max(h[a], h[b]);
    }
    Layout layout;
    layout.scale = std::min((1.0 - 4.0 * pad) / widest, (1.0 - 2.0 * rows * pad) / totalHeight);
    const double s = layout.scale;
    double v = (1.0 - (totalHeight * s + 2.0 * rows * pad)) / 2.0;
    for (int r = 0; r < rows; ++r) {
        size_t a = static_cast<size_t>(2 * r), b = a + 1;
        double rowHeight = std::max(h[a], h[b]) * s + 2.0 * pad;
        double u = (1.0 - ((w[a] + w[b]) * s + 4.0 * pad)) / 2.0;
        for (size_t f : {a, b}) {
            UvRect& rect = layout.rects[f];
            rect.u0 = u + pad;
            rect.u1 = rect.u0 + w[f] * s;
            rect.v0 = v + (rowHeight - h[f] * s) / 2.0;
            rect.v1 = rect.v0 + h[f] * s;
            u += w[f] * s + 2.0 * pad;
        }
        v += rowHeight;
    }
    return layout;
}

const Layout& layout() {
    static const Layout kLayout = computeLayout();
    return kLayout;
}

/// UV of the outer-box point p on face f.
Vec2 uvOf(size_t f, const Vec3& p) {
    const Face& face = kFaces[f];
    const UvRect& rect = layout().rects[f];
    const double s = layout().scale;
    double cT = face.tSign * p[static_cast<size_t>(face.tAxis)];
    double cB = face.bSign * p[static_cast<size_t>(face.bAxis)];
    return {rect.u0 + s * (cT + outerHalfExtent(face.tAxis)), rect.v0 + s * (outerHalfExtent(face.bAxis) - cB)};
}

/// The outer-box point of face f that uv maps to (uv may lie outside the island).
Vec3 outerPointOf(size_t f, const Vec2& uv) {
    const Face& face = kFaces[f];
    const UvRect& rect = layout().rects[f];
    const double s = layout().scale;
    Vec3 p{};
    p[static_cast<size_t>(face.nAxis)] = face.nSign * outerHalfExtent(face.nAxis);
    p[static_cast<size_t>(face.tAxis)] = face.tSign * ((uv[0] - rect.u0) / s - outerHalfExtent(face.tAxis));
    p[static_cast<size_t>(face.bAxis)] = face.bSign * (outerHalfExtent(face.bAxis) - (uv[1] - rect.v0) / s);
    return p;
}

/// Moves an outer-box point onto the rounded box; also gives the unit normal there.
Vec3 surfacePoint(const Vec3& p, Vec3* normal) {
    Vec3 q{}, d{};
    for (size_t a = 0; a < 3; ++a) {
        q[a] = std::clamp(p[a], -kSampleAssetInnerHalfExtents[a], kSampleAssetInnerHalfExtents[a]);
        d[a] = p[a] - q[a];
    }
    double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    Vec3 n{d[0] / len, d[1] / len, d[2] / len};
    if (normal) *normal = n;
    return {q[0] + kSampleAssetRadius * n[0], q[1] + kSampleAssetRadius * n[1], q[2] + kSampleAssetRadius * n[2]};
}

/// Grid coordinates along one axis, ascending from -H to H, exactly symmetric
/// (c[n - i] == -c[i]) so faces whose frames run the other way share vertices.
std::vector<double> axisCoordinates(int axis, int tessellation) {
    const double h = kSampleAssetInnerHalfExtents[static_cast<size_t>(axis)];
    const double r = kSampleAssetRadius;
    const int bandSegments = (tessellation + 1) / 2;
    const double flatSegment = kPi * r / tessellation;  // twice a quarter circle's segment
    const int flatSegments = std::max(1, static_cast<int>(std::lround(2.0 * h / flatSegment)));

    std::vector<double> band;  // h .. H, uniform in angle over 0..45 degrees
    band.push_back(h);
    for (int k = 1; k < bandSegments; ++k) band.push_back(h + r * std::tan(kPi / 4.0 * k / bandSegments));
    band.push_back(outerHalfExtent(axis));

    std::vector<double> c;
    for (size_t k = band.size(); k-- > 1;) c.push_back(-band[k]);  // -H .. (excluding -h)
    for (int j = 0; j <= flatSegments; ++j) c.push_back(h * (2 * j - flatSegments) / flatSegments);
    c.front() = -outerHalfExtent(axis);
    c[band.size() - 1] = -h;  // the flat span's first point, exactly
    c.back() = h;
    for (size_t k = 1; k < band.size(); ++k) c.push_back(band[k]);
    return c;
}

/// Which island's filled area (the island grown by `gutter` texels) holds uv; -1 if none.
/// The first island wins where two grown areas touch.
int locate(const Vec2& uv, int textureSize) {
    const double g = textureSize > 0 ? sampleAssetGutterTexels(textureSize) / static_cast<double>(textureSize) : 0.0;
    for (size_t f = 0; f < kFaces.size(); ++f) {
        const UvRect& r = layout().rects[f];
        if (uv[0] >= r.u0 - g && uv[0] <= r.u1 + g && uv[1] >= r.v0 - g && uv[1] <= r.v1 + g)
            return static_cast<int>(f);
    }
    return -1;
}

double fract(double x) { return x - std::floor(x); }

std::array<double, 3> hsvToRgb(double hue, double sat, double val) {
    double h6 = fract(hue) * 6.0;
    double i = std::floor(h6);
    double f = h6 - i;
    double p = val * (1.0 - sat), q = val * (1.0 - sat * f), t = val * (1.0 - sat * (1.0 - f));
    switch (static_cast<int>(i) % 6) {
        case 0: return {val, t, p};
        case 1: return {q, val, p};
        case 2: return {p, val, t};
        case 3: return {p, q, val};
        case 4: return {t, p, val};
        default: return {val, p, q};
    }
}

uint8_t quantise(double v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

}  // namespace

std::array<UvRect, kSampleAssetIslandCount> sampleAssetIslands() { return layout().rects; }

int sampleAssetIslandAt(const std::array<double, 2>& uv) {
    for (size_t f = 0; f < kFaces.size(); ++f)
        if (layout().rects[f].containsStrictly(uv)) return static_cast<int>(f);
    return -1;
}

int sampleAssetGutterTexels(int textureSize) { return std::min(8, std::max(1, textureSize / 128)); }

std::optional<std::array<double, 3>> sampleAssetSurfacePoint(const std::array<double, 2>& uv,
                                                             const SampleAssetOptions& options) {
    int f = locate(uv, options.textureSize);
    if (f < 0) return std::nullopt;
    return surfacePoint(outerPointOf(static_cast<size_t>(f), uv), nullptr);
}

std::array<double, 3> sampleAssetColor(const std::array<double, 3>& point) {
    long parity = 0;
    for (double x : point)
        parity += static_cast<long>(std::floor((x + kSampleAssetCheckerOffset) / kSampleAssetCheckerSize));
    const double hy = outerHalfExtent(1);
    double hue = 0.55 + 0.30 * point[0] + 0.15 * point[2];
    double val = 0.5 + 0.45 * std::clamp((point[1] + hy) / (2.0 * hy), 0.0, 1.0);
    std::array<double, 3> rgb = hsvToRgb(hue, 0.7, val);
    if (parity & 1) {
        for (double& c : rgb) c *= 0.4;
    }
    return rgb;
}

std::array<uint8_t, 3> sampleAssetColor8(const std::array<double, 3>& point) {
    std::array<double, 3> c = sampleAssetColor(point);
    return {quantise(c[0]), quantise(c[1]), quantise(c[2])};
}

std::array<uint8_t, 3> sampleAssetTexel(const SampleAsset& asset, const std::array<double, 2>& uv) {
    std::array<uint8_t, 4> t = sampleNearest(asset.baseColor, uv);
    return {t[0], t[1], t[2]};
}

Result<SampleAsset> makeSampleAsset(const SampleAssetOptions& options) {
    if (options.textureSize < 64 || options.textureSize > 8192)
        return invalidArgument("sample asset texture size " + std::to_string(options.textureSize) +
                               " is out of range (64 to 8192)");
    if (options.tessellation < 1 || options.tessellation > 64)
        return invalidArgument("sample asset tessellation " + std::to_string(options.tessellation) +
                               " is out of range (1 to 64)");

    SampleAsset asset;
    asset.islands = layout().rects;
    std::array<std::vector<double>, 3> coords;
    for (int a = 0; a < 3; ++a) coords[static_cast<size_t>(a)] = axisCoordinates(a, options.tessellation);

    TriangleMesh& mesh = asset.mesh;
    for (size_t f = 0; f < kFaces.size(); ++f) {
        const Face& face = kFaces[f];
        const std::vector<double>& ct = coords[static_cast<size_t>(face.tAxis)];
        const std::vector<double>& cb = coords[static_cast<size_t>(face.bAxis)];
        const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
        const uint32_t rowLength = static_cast<uint32_t>(ct.size());
        for (double b : cb) {
            for (double t : ct) {
                Vec3 p{};
                p[static_cast<size_t>(face.nAxis)] = face.nSign * outerHalfExtent(face.nAxis);
                p[static_cast<size_t>(face.tAxis)] = face.tSign * t;
                p[static_cast<size_t>(face.bAxis)] = face.bSign * b;
                Vec3 n{};
                Vec3 pos = surfacePoint(p, &n);
                Vec2 uv = uvOf(f, p);
                mesh.positions.push_back({static_cast<float>(pos[0]), static_cast<float>(pos[1]),
                                          static_cast<float>(pos[2])});
                mesh.normals.push_back({static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
                mesh.uvs.push_back({static_cast<float>(uv[0]), static_cast<float>(uv[1])});
            }
        }
        // Quads (i, j)..(i+1, j+1): counter-clockwise in (T, B), i.e. seen from outside.
        for (uint32_t j = 0; j + 1 < cb.size(); ++j) {
            for (uint32_t i = 0; i + 1 < rowLength; ++i) {
                uint32_t a = base + j * rowLength + i, b = a + 1, c = b + rowLength, d = a + rowLength;
                mesh.triangles.push_back({a, b, c});
                mesh.triangles.push_back({a, c, d});
            }
        }
    }

    const int size = options.textureSize;
    asset.baseColor = Image(size, size, 3);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            Vec2 uv{(x + 0.5) / size, (y + 0.5) / size};
            int f = locate(uv, size);
            if (f < 0) continue;  // stays black
            std::array<uint8_t, 3> c =
                sampleAssetColor8(surfacePoint(outerPointOf(static_cast<size_t>(f), uv), nullptr));
            uint8_t* px = asset.baseColor.texel(x, y);
            px[0] = c[0];
            px[1] = c[1];
            px[2] = c[2];
        }
    }
    return asset;
}

}  // namespace octex
