// libFuzzer target oct_reader (tests/fuzz/README.md): readOctBytes (fuzz_entries.h), with a
// mutator that recomputes the .oct checksums after most mutations (resealOct).
#include "checksum_reseal.h"
#include "fuzz_entries.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    octex::fuzz::stopOn(octex::fuzz::readOctBytes(data, size));
    return 0;
}

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t maxSize, unsigned int seed) {
    return octex::fuzz::mutateAndReseal(data, size, maxSize, seed, octex::fuzz::resealOct);
}
