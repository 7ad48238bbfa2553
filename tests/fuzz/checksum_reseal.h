// Checksums recomputed after a mutation, so a fuzzer's mutated .oct or .octr
// reaches the structural checks behind the checksum checks (the custom
// mutators of oct_reader_fuzz.cpp and octr_reader_fuzz.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace octex::fuzz {

/// A .oct (formats/oct/SPEC.md §6): the last 8 bytes become the XXH3-64 of
/// every byte before them. Nothing when the bytes are shorter than 16.
void resealOct(uint8_t* data, size_t size);

/// A .octr (formats/octr/SPEC.md §6, §8): each index entry's checksum becomes
/// the XXH3-64 of the tile it points at (when the entry and its tile lie
/// within the bytes), then the trailer's checksum the XXH3-64 of the directory
/// (bytes 0 .. tiles_offset − 1), at tiles_offset + tiles_bytes + 8 (when the
/// trailer lies within the bytes). Nothing for bytes shorter than the 128 of
/// a 2.0 header.
void resealOctr(uint8_t* data, size_t size);

}  // namespace octex::fuzz
