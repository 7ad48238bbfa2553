// Channel layouts: what one stored texture value is (DESIGN.md §1).
//
// A texture holds 1–4 channels per value, all of one sample type, in one
// colour space, with one role. Values are stored packed, channel after channel,
// little-endian, `bytesPerValue()` bytes each. Interpolation and averaging are
// done in linear light: sRGB-encoded colour channels are decoded first. Alpha
// (when present, always the last channel) is linear in every colour space.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "octex/status.h"

namespace octex {

/// Storage type of one channel sample.
enum class SampleType : uint8_t {
    U8 = 0,   ///< unsigned 8-bit, [0,255] ↦ [0,1]
    U16 = 1,  ///< unsigned 16-bit, [0,65535] ↦ [0,1]
    F16 = 2,  ///< IEEE half float, unclamped
    F32 = 3,  ///< IEEE single float, unclamped
};

/// How the colour channels are encoded (alpha is always linear).
enum class ColorSpace : uint8_t {
    Srgb = 0,    ///< sRGB transfer function; decoded to linear before filtering
    Linear = 1,  ///< linear light
    Data = 2,    ///< not colour (roughness, occlusion, ...): filtered as is
};

/// What the texture is used for (the glTF material slot it came from).
enum class Role : uint8_t {
    Other = 0,
    BaseColor = 1,
    Emissive = 2,
    MetallicRoughness = 3,
    Occlusion = 4,
};

/// Bytes of one sample of type `t`.
size_t sampleBytes(SampleType t);

/// The range a value solved for (fitted or interpolated values) is clamped
/// to before encodeValue(): [0, 1] for U8 and U16 (what they store), ±65504
/// for F16 and F32 (the half range, so the value fits either float type).
void storableRange(SampleType t, double& lo, double& hi);

/// Names as used in reports and metadata: "u8", "srgb", "baseColor", ...
const char* toString(SampleType t);
const char* toString(ColorSpace s);
const char* toString(Role r);

/// The layout of one stored value.
struct ChannelLayout {
    uint8_t channels = 3;  ///< 1..4
    SampleType type = SampleType::U8;
    ColorSpace space = ColorSpace::Srgb;
    Role role = Role::BaseColor;
    bool hasAlpha = false;  ///< the last channel is alpha (needs channels == 2 or 4)

    size_t bytesPerValue() const { return channels * sampleBytes(type); }
    /// Whether channel `c` is decoded with the sRGB curve (colour channel of an sRGB layout).
    bool isSrgbChannel(int c) const { return space == ColorSpace::Srgb && !(hasAlpha && c == channels - 1); }
    /// Checks the ranges above; InvalidArgument naming the bad field otherwise.
    Status validate() const;

    bool operator==(const ChannelLayout& o) const {
        return channels == o.channels && type == o.type && space == o.space && role == o.role && hasAlpha == o.hasAlpha;
    }
    bool operator!=(const ChannelLayout& o) const { return !(*this == o); }
};

/// sRGB transfer function and its inverse, on [0,1].
float srgbToLinear(float v);
float linearToSrgb(float v);

/// Decodes one stored value into `out[0..channels)` as linear floats:
/// integers scaled to [0,1], sRGB colour channels decoded.
void decodeValue(const ChannelLayout& layout, const uint8_t* stored, float* out);

/// Decodes one stored value into `out[0..channels)` in its stored encoding
/// scaled to [0,1] (DESIGN.md §12.1: integers over their maximum, sRGB colour
/// channels sRGB-encoded), the units of every colour tolerance: decodeValue()
/// followed by the sRGB curve on the sRGB channels, as toStoredSpace() does.
void decodeStoredScaled(const ChannelLayout& layout, const uint8_t* stored, float* out);

/// Encodes linear floats `in[0..channels)` into the stored form (the inverse
/// of decodeValue): sRGB colour channels encoded, integers rounded to nearest
/// and clamped. Deterministic bit for bit.
void encodeValue(const ChannelLayout& layout, const float* in, uint8_t* stored);

}  // namespace octex
