// libFuzzer target camera_reader (tests/fuzz/README.md): parseCameraBytes (fuzz_entries.h).
#include "fuzz_entries.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    octex::fuzz::stopOn(octex::fuzz::parseCameraBytes(data, size));
    return 0;
}
