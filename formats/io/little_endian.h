// Little-endian encoding of fixed-size fields (every octex format is little-endian).
#pragma once

#include <cstdint>
#include <cstring>

namespace octex::le {

template <typename T>
inline void put(uint8_t* p, T v) {
    uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(T));
    for (size_t b = 0; b < sizeof(T); ++b) p[b] = uint8_t(bits >> (8 * b));
}

template <typename T>
inline T get(const uint8_t* p) {
    uint64_t bits = 0;
    for (size_t b = 0; b < sizeof(T); ++b) bits |= uint64_t(p[b]) << (8 * b);
    T v;
    std::memcpy(&v, &bits, sizeof(T));
    return v;
}

}  // namespace octex::le
