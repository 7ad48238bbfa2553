// ValueDecoder: decodeValue() with a table for 8-bit samples (internal to the look-up).
#pragma once

#include <array>
#include <cstdint>

#include "octex/channels.h"

namespace octex {

/// Four floats in one vector register (GCC and Clang vector extensions): the
/// channels of a value are weighted and summed together.
typedef float Float4 __attribute__((vector_size(16)));

/// Decodes stored values to linear floats exactly as decodeValue() does, an
/// 8-bit sample by table look-up instead of the sRGB curve.
class ValueDecoder {
public:
    explicit ValueDecoder(const ChannelLayout& layout) : m_layout(layout) {
        if (layout.type != SampleType::U8) return;
        for (int c = 0; c < layout.channels; ++c) m_table[size_t(c)] = m_u8[layout.isSrgbChannel(c) ? 1 : 0].data();
        ChannelLayout one = layout;
        one.channels = 1;
        one.hasAlpha = false;
        for (int curve = 0; curve < 2; ++curve) {
            one.space = curve ? ColorSpace::Srgb : ColorSpace::Linear;
            for (int b = 0; b < 256; ++b) {
                const uint8_t byte = uint8_t(b);
                decodeValue(one, &byte, &m_u8[size_t(curve)][size_t(b)]);
            }
        }
    }

    ValueDecoder(const ValueDecoder&) = delete;  // m_table points into this object
    ValueDecoder& operator=(const ValueDecoder&) = delete;

    int channels() const { return m_layout.channels; }

    void decode(const uint8_t* stored, float* out) const {
        if (m_layout.type == SampleType::U8) {
            for (int c = 0; c < m_layout.channels; ++c) out[c] = m_table[size_t(c)][stored[c]];
            return;
        }
        decodeValue(m_layout, stored, out);
    }

    /// decode() into the lanes of a vector, the lanes past the layout's channels 0.
    /// (Built lane by lane from the tables: a vector loaded from four floats
    /// just stored one by one would wait for the stores to land.)
    Float4 decode4(const uint8_t* stored) const {
        if (m_layout.type == SampleType::U8) {
            const std::array<const float*, 4>& t = m_table;
            switch (m_layout.channels) {
                case 1: return Float4{t[0][stored[0]], 0.0f, 0.0f, 0.0f};
                case 2: return Float4{t[0][stored[0]], t[1][stored[1]], 0.0f, 0.0f};
                case 3: return Float4{t[0][stored[0]], t[1][stored[1]], t[2][stored[2]], 0.0f};
                default: return Float4{t[0][stored[0]], t[1][stored[1]], t[2][stored[2]], t[3][stored[3]]};
            }
        }
        float decoded[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        decodeValue(m_layout, stored, decoded);
        return Float4{decoded[0], decoded[1], decoded[2], decoded[3]};
    }

private:
    ChannelLayout m_layout;
    std::array<std::array<float, 256>, 2> m_u8{};  // linear, sRGB
    std::array<const float*, 4> m_table{};         // per channel: its row of m_u8
};

}  // namespace octex
