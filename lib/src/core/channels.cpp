// Channel layouts: sample sizes, names, and the stored <-> linear float conversion.
#include "octex/channels.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace octex {

size_t sampleBytes(SampleType t) {
    switch (t) {
        case SampleType::U8: return 1;
        case SampleType::U16: return 2;
        case SampleType::F16: return 2;
        case SampleType::F32: return 4;
    }
    return 0;
}

void storableRange(SampleType t, double& lo, double& hi) {
    const bool integer = t == SampleType::U8 || t == SampleType::U16;
    lo = integer ? 0.0 : -65504.0;
    hi = integer ? 1.0 : 65504.0;
}

const char* toString(SampleType t) {
    switch (t) {
        case SampleType::U8: return "u8";
        case SampleType::U16: return "u16";
        case SampleType::F16: return "f16";
        case SampleType::F32: return "f32";
    }
    return "invalid";
}

const char* toString(ColorSpace s) {
    switch (s) {
        case ColorSpace::Srgb: return "srgb";
        case ColorSpace::Linear: return "linear";
        case ColorSpace::Data: return "data";
    }
    return "invalid";
}

const char* toString(Role r) {
    switch (r) {
        case Role::Other: return "other";
        case Role::BaseColor: return "baseColor";
        case Role::Emissive: return "emissive";
        case Role::MetallicRoughness: return "metallicRoughness";
        case Role::Occlusion: return "occlusion";
    }
    return "invalid";
}

Status ChannelLayout::validate() const {
    if (channels < 1 || channels > 4)
        return invalidArgument("channel count " + std::to_string(channels) + " is not 1..4");
    if (uint8_t(type) > uint8_t(SampleType::F32))
        return invalidArgument("sample type " + std::to_string(unsigned(type)) + " is unknown");
    if (uint8_t(space) > uint8_t(ColorSpace::Data))
        return invalidArgument("colour space " + std::to_string(unsigned(space)) + " is unknown");
    if (uint8_t(role) > uint8_t(Role::Occlusion))
        return invalidArgument("role " + std::to_string(unsigned(role)) + " is unknown");
    if (hasAlpha && channels != 2 && channels != 4)
        return invalidArgument("alpha needs 2 or 4 channels, not " + std::to_string(channels));
    return Status::ok();
}

float srgbToLinear(float v) {
    if (v <= 0.04045f) return v / 12.92f;
    return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float v) {
    if (v <= 0.0031308f) return v * 12.92f;
    return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

void decodeValue(const ChannelLayout& layout, const uint8_t* stored, float* out) {
    for (int c = 0; c < layout.channels; ++c) {
        float v = 0.0f;
        switch (layout.type) {
            case SampleType::U8: v = float(stored[c]) / 255.0f; break;
            case SampleType::U16: {
                const unsigned u = unsigned(stored[2 * c]) | unsigned(stored[2 * c + 1]) << 8;
                v = float(u) / 65535.0f;
                break;
            }
            case SampleType::F16: {
                Imath::half h;
                h.setBits(uint16_t(stored[2 * c] | stored[2 * c + 1] << 8));
                v = float(h);
                break;
            }
            case SampleType::F32: {
                uint32_t bits = uint32_t(stored[4 * c]) | uint32_t(stored[4 * c + 1]) << 8 |
                                uint32_t(stored[4 * c + 2]) << 16 | uint32_t(stored[4 * c + 3]) << 24;
                std::memcpy(&v, &bits, 4);
                break;
            }
        }
        out[c] = layout.isSrgbChannel(c) ? srgbToLinear(v) : v;
    }
}

namespace {
uint32_t quantize(float v, float maxCode) {
    if (!(v > 0.0f)) return 0;  // also maps NaN to 0
    return uint32_t(std::lround(std::min(v, 1.0f) * maxCode));
}
}  // namespace

void decodeStoredScaled(const ChannelLayout& layout, const uint8_t* stored, float* out) {
    decodeValue(layout, stored, out);
    for (int c = 0; c < layout.channels; ++c)
        if (layout.isSrgbChannel(c) && !std::isnan(out[c])) out[c] = linearToSrgb(out[c]);
}

void encodeValue(const ChannelLayout& layout, const float* in, uint8_t* stored) {
    for (int c = 0; c < layout.channels; ++c) {
        const float v = layout.isSrgbChannel(c) ? linearToSrgb(std::clamp(in[c], 0.0f, 1.0f)) : in[c];
        switch (layout.type) {
            case SampleType::U8: stored[c] = uint8_t(quantize(v, 255.0f)); break;
            case SampleType::U16: {
                const uint32_t u = quantize(v, 65535.0f);
                stored[2 * c] = uint8_t(u);
                stored[2 * c + 1] = uint8_t(u >> 8);
                break;
            }
            case SampleType::F16: {
                const uint16_t bits = Imath::half(v).bits();
                stored[2 * c] = uint8_t(bits);
                stored[2 * c + 1] = uint8_t(bits >> 8);
                break;
            }
            case SampleType::F32: {
                uint32_t bits;
                std::memcpy(&bits, &v, 4);
                for (int b = 0; b < 4; ++b) stored[4 * c + b] = uint8_t(bits >> (8 * b));
                break;
            }
        }
    }
}

}  // namespace octex
