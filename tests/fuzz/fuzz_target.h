// What every libFuzzer target of tests/fuzz shares: an entry function's
// broken promise (fuzz_entries.h) stops the run as a crash, so libFuzzer
// keeps the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t maxSize);

namespace octex::fuzz {

/// Aborts, printing the problem, when `problem` is not empty.
inline void stopOn(const std::string& problem) {
    if (problem.empty()) return;
    std::fprintf(stderr, "octex fuzz: %s\n", problem.c_str());
    std::abort();
}

/// How often the checksummed formats' mutators keep a mutation as it is,
/// without recomputing its checksums, so the checksum checks stay covered.
inline constexpr unsigned kPlainMutationEvery = 8;

/// The checksummed formats' LLVMFuzzerCustomMutator: libFuzzer's own mutation,
/// then `reseal` (checksum_reseal.h) except once in kPlainMutationEvery.
inline size_t mutateAndReseal(uint8_t* data, size_t size, size_t maxSize, unsigned int seed,
                              void (*reseal)(uint8_t*, size_t)) {
    size = LLVMFuzzerMutate(data, size, maxSize);
    if (seed % kPlainMutationEvery != 0) reseal(data, size);
    return size;
}

}  // namespace octex::fuzz
