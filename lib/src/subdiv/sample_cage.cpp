// makeSampleCage: the generated cages and their map (sample_cage.h).
#include "octex/sample_cage.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "octex/channels.h"

namespace octex {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Faces {
    std::vector<std::array<double, 3>> positions;
    std::vector<std::vector<uint32_t>> faces;
};

Faces cutBox() {
    Faces f;
    // Box corners i (bit 0: x, bit 1: y, bit 2: z), corner 7 replaced by three
    // points a third of the way along its edges: 7 (toward 6, -x), 8 (toward 5, -y), 9 (toward 3, -z).
    for (int i = 0; i < 7; ++i) f.positions.push_back({i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0});
    f.positions.push_back({1.0 / 3.0, 1.0, 1.0});
    f.positions.push_back({1.0, 1.0 / 3.0, 1.0});
    f.positions.push_back({1.0, 1.0, 1.0 / 3.0});
    f.faces = {
        {0, 2, 3, 1},     // z = -1
        {0, 1, 5, 4},     // y = -1
        {0, 4, 6, 2},     // x = -1
        {4, 5, 8, 7, 6},  // z = +1
        {2, 6, 7, 9, 3},  // y = +1
        {1, 3, 9, 8, 5},  // x = +1
        {7, 8, 9},        // the cut
    };
    return f;
}

Faces octahedron() {
    Faces f;
    f.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    f.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    return f;
}

// A face's colour: hues around the circle, in linear light.
std::array<double, 3> faceColour(size_t face, size_t faces) {
    const double h = 6.0 * double(face) / double(faces);
    const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
    const int sector = int(h);
    std::array<double, 3> rgb{};
    switch (sector % 6) {
        case 0: rgb = {1, x, 0}; break;
        case 1: rgb = {x, 1, 0}; break;
        case 2: rgb = {0, 1, x}; break;
        case 3: rgb = {0, x, 1}; break;
        case 4: rgb = {x, 0, 1}; break;
        default: rgb = {1, 0, x}; break;
    }
    for (double& c : rgb) c = 0.15 + 0.7 * c;
    return rgb;
}

}  // namespace

Result<SampleCage> makeSampleCage(SubdivisionScheme scheme, int textureSize) {
    if (textureSize < 64 || textureSize > 8192)
        return invalidArgument("sample cage: map size " + std::to_string(textureSize) + " is not 64..8192");
    const Faces f = scheme == SubdivisionScheme::Loop ? octahedron() : cutBox();
    SampleCage out;
    PolygonCage& c = out.cage;
    c.positions = f.positions;
    const size_t cells = size_t(std::ceil(std::sqrt(double(f.faces.size()))));
    const double cell = 1.0 / double(cells);
    PolygonCage::UvSet uv;
    for (size_t n = 0; n < f.faces.size(); ++n) {
        const std::vector<uint32_t>& face = f.faces[n];
        c.faceSizes.push_back(uint32_t(face.size()));
        const double u0 = double(n % cells) * cell, v0 = double(n / cells) * cell;
        for (size_t k = 0; k < face.size(); ++k) {
            c.faceVertices.push_back(face[k]);
            // A quad on its cell's square, others on a regular polygon; counter-clockwise
            // with v up, so clockwise in glTF's v-down image: v is flipped.
            double x = 0.0, y = 0.0;
            if (face.size() == 4) {
                x = (k == 1 || k == 2) ? 1.0 : 0.0;
                y = k >= 2 ? 1.0 : 0.0;
            } else {
                const double a = 2.0 * kPi * double(k) / double(face.size()) - 0.5 * kPi;
                x = 0.5 + 0.5 * std::cos(a);
                y = 0.5 + 0.5 * std::sin(a);
            }
            uv.corners.push_back(uint32_t(uv.values.size()));
            uv.values.push_back({float(u0 + cell * (0.2 + 0.6 * x)), float(v0 + cell * (0.8 - 0.6 * y))});
        }
    }
    c.uvSets.push_back(uv);
    if (scheme == SubdivisionScheme::Loop) {
        c.creases.push_back({0, 2, 10.0f});
    } else {
        c.creases = {{0, 2, 10.0f}, {2, 3, 10.0f}, {3, 1, 10.0f}, {1, 0, 10.0f}, {0, 4, 2.0f}};
        c.corners.push_back({0, 10.0f});
    }

    out.baseColor = Image(textureSize, textureSize, 3);
    for (int y = 0; y < textureSize; ++y)
        for (int x = 0; x < textureSize; ++x) {
            const double u = (x + 0.5) / textureSize, v = (y + 0.5) / textureSize;
            const size_t cx = std::min(cells - 1, size_t(u / cell)), cy = std::min(cells - 1, size_t(v / cell));
            const size_t face = cy * cells + cx;
            std::array<double, 3> rgb =
                face < f.faces.size() ? faceColour(face, f.faces.size()) : std::array<double, 3>{0.5, 0.5, 0.5};
            const double fu = u / cell - double(cx), fv = v / cell - double(cy);
            const bool light = (int(fu * 8.0) + int(fv * 8.0)) % 2 == 0;
            for (double& ch : rgb) ch = std::clamp(ch * (light ? 1.0 : 0.55) * (0.7 + 0.3 * fv), 0.0, 1.0);
            for (int k = 0; k < 3; ++k)
                out.baseColor.texel(x, y)[k] = uint8_t(std::lround(linearToSrgb(float(rgb[size_t(k)])) * 255.0f));
        }
    return out;
}

}  // namespace octex
