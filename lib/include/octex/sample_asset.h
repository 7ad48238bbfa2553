// The generated sample asset: a UV-mapped rounded box and its procedural map.
//
// `make demo`, the pipeline examples and the tests convert this asset, so it is
// fully determined by its options (same options, same bytes) and its colour is
// known analytically everywhere on the surface.
//
// Shape. A box with inner half-extents kSampleAssetInnerHalfExtents, grown by a
// ball of radius kSampleAssetRadius (flat faces, quarter-cylinder edges, eighth-
// sphere corners), centred on the origin, y up. Each of the six faces owns the
// half of every rounded edge and the part of every corner nearest to it: the
// face's grid is laid on the flat face of the outer box (half-extents H = inner
// + radius) and every grid point p is moved to clamp(p, -h, h) + r * n, n the
// unit vector from that clamped point to p. Edges are tessellated uniformly in
// angle, so neighbouring faces meet on exactly the same vertex positions: the
// surface is closed and watertight once seam vertices are welded by position.
//
// UV layout. Six islands, one per face, each an axis-aligned rectangle (the
// face's grid maps affinely onto it), all at one texel density, packed in
// three rows: (+y, -y), (+z, -z), (+x, -x), with kSampleAssetPaddingUv of
// empty space around every island. Seen from outside, a face's picture is
// upright and not mirrored; on the four side faces image-up is +y.
//
// Texture. The colour is a function of the surface point (sampleAssetColor): a
// 3D checkerboard (sharp edges, continuous across the UV seams) over a smooth
// hue gradient along x and z and a brightness gradient along y. Each texel whose
// centre lies in an island, or within sampleAssetGutterTexels() texels of it,
// holds the colour of the surface point its UV maps to (beyond the island edge
// that is the surface just across the seam, so bilinear filtering at island
// borders blends the right colours). Other texels are black.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "octex/mesh.h"
#include "octex/status.h"

namespace octex {

/// Half-extents of the box before rounding (x, y, z), in model units.
inline constexpr std::array<double, 3> kSampleAssetInnerHalfExtents{{0.8, 0.5, 0.6}};
/// Radius of the rounded edges and corners.
inline constexpr double kSampleAssetRadius = 0.2;
/// Edge of a checker cube; checker planes sit at kSampleAssetCheckerOffset + k * size
/// on every axis (no face plane lies on one).
inline constexpr double kSampleAssetCheckerSize = 0.25;
inline constexpr double kSampleAssetCheckerOffset = 0.125;
/// Empty UV space kept around each island (1/64: 16 texels at 1024).
inline constexpr double kSampleAssetPaddingUv = 1.0 / 64.0;
/// Number of UV islands (one per box face).
inline constexpr int kSampleAssetIslandCount = 6;

struct SampleAssetOptions {
    /// Width and height of the square baseColor map, 64..8192.
    int textureSize = 1024;
    /// Segments per quarter circle of a rounded edge (each face takes half of
    /// them, rounded up), 1..64; flat spans get segments about twice as long.
    int tessellation = 8;
};

/// A rectangle in UV space (glTF convention: v down), u0 < u1, v0 < v1.
struct UvRect {
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    bool containsStrictly(const std::array<double, 2>& uv) const {
        return uv[0] > u0 && uv[0] < u1 && uv[1] > v0 && uv[1] < v1;
    }
};

struct SampleAsset {
    TriangleMesh mesh;  ///< positions, unit normals, UVs, triangles (CCW seen from outside)
    Image baseColor;    ///< textureSize x textureSize, RGB8, sRGB-encoded
    std::array<UvRect, kSampleAssetIslandCount> islands;  ///< island i is mesh part / face i
};

/// Builds the asset. InvalidArgument when an option is out of range.
Result<SampleAsset> makeSampleAsset(const SampleAssetOptions& options = {});

/// The island rectangles (the same for every option value), in the order
/// +y, -y, +z, -z, +x, -x.
std::array<UvRect, kSampleAssetIslandCount> sampleAssetIslands();

/// The island whose rectangle contains uv strictly inside, or -1.
int sampleAssetIslandAt(const std::array<double, 2>& uv);

/// How many texels beyond each island edge the map is filled for a texture of
/// this size: min(8, max(1, size / 128)).
int sampleAssetGutterTexels(int textureSize);

/// The point of the ideal (smooth) rounded box that `uv` maps to, when uv lies in
/// an island or in the filled gutter around it (for options.textureSize);
/// nullopt elsewhere. The mesh's own surface is within its chordal error of it.
std::optional<std::array<double, 3>> sampleAssetSurfacePoint(const std::array<double, 2>& uv,
                                                             const SampleAssetOptions& options = {});

/// The intended colour at a surface point, sRGB-encoded RGB in [0, 1]. Defined
/// for any point; meaningful on (or near) the surface.
std::array<double, 3> sampleAssetColor(const std::array<double, 3>& point);
/// sampleAssetColor quantised to 8 bits (round to nearest) — what the map stores.
std::array<uint8_t, 3> sampleAssetColor8(const std::array<double, 3>& point);

/// The asset's texture colour at uv: the nearest texel (REPEAT wrap), RGB.
std::array<uint8_t, 3> sampleAssetTexel(const SampleAsset& asset, const std::array<double, 2>& uv);

}  // namespace octex
