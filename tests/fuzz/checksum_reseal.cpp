// Checksums recomputed after a mutation (checksum_reseal.h).
#include "checksum_reseal.h"

#include <xxhash.h>

namespace octex::fuzz {

namespace {

// formats/octr/SPEC.md §3 (header) and §6 (index entry).
constexpr size_t kOctrMinHeaderBytes = 128;
constexpr size_t kOctrTileCountAt = 88, kOctrIndexOffsetAt = 96, kOctrTilesOffsetAt = 104, kOctrTilesBytesAt = 112;
constexpr size_t kIndexEntryBytes = 32;
constexpr size_t kEntryOffsetAt = 0, kEntryStoredBytesAt = 8, kEntryChecksumAt = 24;
constexpr size_t kTrailerBytes = 16, kChecksumBytes = 8;

uint64_t getLe(const uint8_t* p, size_t bytes) {
    uint64_t v = 0;
    for (size_t i = 0; i < bytes; ++i) v |= uint64_t(p[i]) << (8 * i);
    return v;
}

void putU64(uint8_t* p, uint64_t v) {
    for (size_t i = 0; i < 8; ++i) p[i] = uint8_t(v >> (8 * i));
}

}  // namespace

void resealOct(uint8_t* data, size_t size) {
    if (size < kTrailerBytes) return;
    putU64(data + size - kChecksumBytes, XXH3_64bits(data, size - kChecksumBytes));
}

void resealOctr(uint8_t* data, size_t size) {
    if (size < kOctrMinHeaderBytes) return;
    const uint64_t tileCount = getLe(data + kOctrTileCountAt, 4);
    const uint64_t indexOffset = getLe(data + kOctrIndexOffsetAt, 8);
    const uint64_t tilesOffset = getLe(data + kOctrTilesOffsetAt, 8);
    const uint64_t tilesBytes = getLe(data + kOctrTilesBytesAt, 8);
    for (uint64_t k = 0; k < tileCount && indexOffset <= size; ++k) {
        if (k >= (size - indexOffset) / kIndexEntryBytes) break;
        uint8_t* entry = data + indexOffset + k * kIndexEntryBytes;
        const uint64_t offset = getLe(entry + kEntryOffsetAt, 8), stored = getLe(entry + kEntryStoredBytesAt, 4);
        if (offset > size || stored > size - offset) continue;
        putU64(entry + kEntryChecksumAt, XXH3_64bits(data + offset, stored));
    }
    if (tilesOffset > size || tilesBytes > size - tilesOffset || size - tilesOffset - tilesBytes < kTrailerBytes)
        return;
    putU64(data + tilesOffset + tilesBytes + kTrailerBytes - kChecksumBytes, XXH3_64bits(data, tilesOffset));
}

}  // namespace octex::fuzz
