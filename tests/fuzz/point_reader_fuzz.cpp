// libFuzzer target point_reader (tests/fuzz/README.md): readPointBytes (fuzz_entries.h).
#include "fuzz_entries.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    octex::fuzz::stopOn(octex::fuzz::readPointBytes(data, size));
    return 0;
}
