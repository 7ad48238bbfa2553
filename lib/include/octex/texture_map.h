// A decoded 2D map in linear float RGBA, and its sampling as glTF defines it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace octex {

/// Sampler wrap modes (glTF's REPEAT, MIRRORED_REPEAT, CLAMP_TO_EDGE).
enum class WrapMode : uint8_t { Repeat, MirroredRepeat, ClampToEdge };

/// A map as four floats per texel, row 0 at the top (glTF: v = 0 is the top
/// edge). Colour channels are linear (sRGB maps are decoded when read); a map
/// with fewer channels is widened: grey → RGB, missing alpha → 1.
struct TextureMap {
    int width = 0, height = 0;
    std::vector<float> texels;  ///< width · height · 4

    const float* texel(int x, int y) const { return &texels[(size_t(y) * size_t(width) + size_t(x)) * 4]; }

    /// Bilinear sample at (u, v), texel centres at ((x + 0.5) / width,
    /// (y + 0.5) / height), neighbours found through the wrap modes. Any
    /// finite u, v (UVs outside [0,1] are common).
    void sampleBilinear(double u, double v, WrapMode wrapS, WrapMode wrapT, float* rgba) const;
};

}  // namespace octex
