// Plain in-memory meshes and images the tools share.
//
// These are deliberately simple value types: the glTF and image adapters in
// formats/ fill them from files and write them back, the library's algorithms
// (rasterising, painting, baking atlases) read them. No file format lives here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "octex/status.h"

namespace octex {

/// An axis-aligned box in double precision. Empty (min > max) when default-constructed.
struct Aabb {
    std::array<double, 3> min{{1.0, 1.0, 1.0}};
    std::array<double, 3> max{{-1.0, -1.0, -1.0}};

    bool empty() const { return min[0] > max[0] || min[1] > max[1] || min[2] > max[2]; }
    /// max - min per axis (zeros when empty).
    std::array<double, 3> extent() const;
    /// Grows the box to contain p.
    void extend(const std::array<double, 3>& p);
};

/// An indexed triangle mesh in its rest pose (DESIGN.md §1 "texture space").
///
/// Attributes are per vertex: `normals` and `uvs` are either empty or hold one
/// entry per position. UVs follow the glTF convention: (0,0) is the top-left
/// corner of the image, u grows to the right and v downwards. Triangles are
/// counter-clockwise seen from their front (glTF's front face). Vertices on a
/// UV seam are duplicated (same position, different UVs).
struct TriangleMesh {
    std::vector<std::array<float, 3>> positions;
    std::vector<std::array<float, 3>> normals;
    std::vector<std::array<float, 2>> uvs;
    std::vector<std::array<uint32_t, 3>> triangles;

    size_t vertexCount() const { return positions.size(); }
    size_t triangleCount() const { return triangles.size(); }
    /// The bounding box of all positions (empty for a mesh without vertices).
    Aabb bounds() const;
};

/// InvalidArgument unless every attribute is empty or one per position and
/// every triangle index is in range.
Status validateMesh(const TriangleMesh& mesh);

/// An 8-bit image: `channels` (1–4) interleaved samples per pixel, rows top to
/// bottom (row 0 is the top of the picture, where glTF's v = 0 is), no padding.
/// Colour images are sRGB-encoded.
struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<uint8_t> pixels;  ///< width * height * channels bytes

    Image() = default;
    /// A black image of the given size.
    Image(int w, int h, int c)
        : width(w),
          height(h),
          channels(c),
          pixels(static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(c), 0) {}

    bool empty() const { return pixels.empty(); }
    /// The first sample of pixel (x, y). Precondition: 0 <= x < width, 0 <= y < height.
    uint8_t* texel(int x, int y) { return pixels.data() + offset(x, y); }
    const uint8_t* texel(int x, int y) const { return pixels.data() + offset(x, y); }

private:
    size_t offset(int x, int y) const {
        return (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
               static_cast<size_t>(channels);
    }
};

/// InvalidArgument unless width, height > 0, channels in 1..4 and the pixel
/// vector holds exactly width * height * channels bytes.
Status validateImage(const Image& image);

/// The texel nearest to `uv` (glTF convention, texel (x, y) covers
/// u in [x/width, (x+1)/width)), with REPEAT wrapping like the glTF default
/// sampler. Samples past `channels` are 0. Precondition: a valid, non-empty image.
std::array<uint8_t, 4> sampleNearest(const Image& image, const std::array<double, 2>& uv);

}  // namespace octex
