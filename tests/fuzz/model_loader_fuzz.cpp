// libFuzzer target model_loader (tests/fuzz/README.md): loadModelBytes (fuzz_entries.h).
#include "fuzz_entries.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    octex::fuzz::stopOn(octex::fuzz::loadModelBytes(data, size));
    return 0;
}
