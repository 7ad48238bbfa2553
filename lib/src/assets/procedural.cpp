// The sphere-shell texture: the cells a sphere passes through, coloured by position.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "octex/procedural.h"

namespace octex {

namespace {

constexpr double kPi = 3.14159265358979323846;

double distanceToRange(double lo, double hi) { return lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0); }
double farthestInRange(double lo, double hi) { return std::max(std::abs(lo), std::abs(hi)); }

// Whether a box whose xy extent lies between squared distances [nearXY2, farXY2]
// from the z axis, and whose z extent is [z0, z1], meets the unit sphere.
bool meetsUnitSphere(double nearXY2, double farXY2, double z0, double z1) {
    const double near = distanceToRange(z0, z1), far = farthestInRange(z0, z1);
    return nearXY2 + near * near <= 1.0 && farXY2 + far * far >= 1.0;
}

}  // namespace

std::array<float, 3> sphereShellColor(const std::array<double, 3>& p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double lat = r > 0.0 ? std::asin(std::clamp(p[1] / r, -1.0, 1.0)) : 0.0;
    const double lon = std::atan2(p[2], p[0]);
    const double brightness = 0.35 + 0.65 * (lat / kPi + 0.5);
    const bool dark = (int(std::floor(lon / (kPi / 8))) + int(std::floor(lat / (kPi / 8)))) & 1;
    const double scale = brightness * (dark ? 0.55 : 1.0);
    std::array<float, 3> c;
    for (int a = 0; a < 3; ++a) c[size_t(a)] = float(scale * (0.5 + 0.5 * std::cos(lon - a * 2.0 * kPi / 3.0)));
    return c;
}

Result<Octree> makeSphereShellTexture(int depth, const OctreeLimits& limits) {
    if (depth < 1 || depth > kMaxDepth)
        return invalidArgument("depth " + std::to_string(depth) + " is not 1.." + std::to_string(kMaxDepth));
    const ChannelLayout layout{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};
    const RootCube root = RootCube::around({-1, -1, -1}, {1, 1, 1}, depth);
    const uint32_t cells = uint32_t(1) << depth;
    const double e = root.cellEdge(depth);

    // One column of cells (i, j, all k) per task. Along k the cells that meet
    // the sphere form two caps around an inside run, which is jumped over.
    std::vector<std::vector<LeafSample>> rows(cells);
    tbb::parallel_for(uint32_t(0), cells, [&](uint32_t i) {
        std::vector<LeafSample>& out = rows[i];
        const double x0 = root.origin[0] + i * e, x1 = x0 + e;
        const auto cellOf = [&](double z) {
            return int64_t(std::clamp(std::floor((z - root.origin[2]) / e), 0.0, double(cells - 1)));
        };
        for (uint32_t j = 0; j < cells; ++j) {
            const double y0 = root.origin[1] + j * e, y1 = y0 + e;
            const double nx = distanceToRange(x0, x1), ny = distanceToRange(y0, y1);
            const double fx = farthestInRange(x0, x1), fy = farthestInRange(y0, y1);
            const double near2 = nx * nx + ny * ny, far2 = fx * fx + fy * fy;
            if (near2 > 1.0) continue;
            const auto zOf = [&](int64_t k) { return root.origin[2] + double(k) * e; };
            const auto outside = [&](int64_t k) {  // wholly outside the sphere along z
                const double near = distanceToRange(zOf(k), zOf(k) + e);
                return near2 + near * near > 1.0;
            };
            const auto meets = [&](int64_t k) { return meetsUnitSphere(near2, far2, zOf(k), zOf(k) + e); };
            const auto emit = [&](int64_t k) {
                LeafSample s;
                s.cell = {depth, i, j, uint32_t(k)};
                const std::array<double, 3> c = root.cellCenter(s.cell);
                encodeValue(layout, sphereShellColor(c).data(), s.value.data());
                s.normalFlags = normalFlagFor(c);
                out.push_back(s);
            };
            const double reach = std::sqrt(1.0 - near2);
            const double inner = std::sqrt(std::max(0.0, 1.0 - far2));
            const int64_t hi = std::min<int64_t>(cellOf(reach) + 1, cells - 1);
            int64_t k = std::max<int64_t>(cellOf(-reach) - 1, 0);
            while (k <= hi && outside(k)) ++k;
            for (; k <= hi && meets(k); ++k) emit(k);
            if (k <= hi && !outside(k)) k = std::max(k, cellOf(inner) - 1);
            while (k <= hi && !outside(k) && !meets(k)) ++k;
            for (; k <= hi && meets(k); ++k) emit(k);
        }
    });

    size_t total = 0;
    for (const auto& r : rows) total += r.size();
    std::vector<LeafSample> samples;
    samples.reserve(total);
    for (auto& r : rows) samples.insert(samples.end(), r.begin(), r.end());
    return buildOctree(layout, root, depth, std::move(samples), limits);
}

}  // namespace octex
