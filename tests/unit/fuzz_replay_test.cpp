// The fuzz targets' inputs replayed in the normal build (issue 18, item 4): every file of
// tests/fuzz/corpus/NAME (the seeds) and tests/fuzz/regressions/NAME (inputs that once
// crashed a target, each fixed in the library) through the entry function of target NAME
// (tests/fuzz/fuzz_entries.h), so `make test` runs them without clang. Under
// make test-sanitize they run with ASan and UBSan too.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "fuzz_entries.h"

namespace octex {
namespace fuzz {

// ctest shows a parameter as gtest prints it: the target's name, not its bytes.
void PrintTo(const FuzzTarget& target, std::ostream* os) { *os << target.name; }

}  // namespace fuzz

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(OCTEX_SOURCE_DIR) / "tests" / "fuzz";

std::vector<uint8_t> readBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The files of `folder`, sorted; none when it does not exist.
std::vector<fs::path> filesIn(const fs::path& folder) {
    std::vector<fs::path> files;
    if (!fs::is_directory(folder)) return files;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

class FuzzReplay : public ::testing::TestWithParam<fuzz::FuzzTarget> {};

TEST_P(FuzzReplay, EverySeedAndRegressionRunsClean) {
    const fuzz::FuzzTarget& target = GetParam();
    const std::vector<fs::path> seeds = filesIn(kFuzzDir / "corpus" / target.name);
    EXPECT_FALSE(seeds.empty()) << "no seeds in tests/fuzz/corpus/" << target.name;
    std::vector<fs::path> inputs = seeds;
    const std::vector<fs::path> regressions = filesIn(kFuzzDir / "regressions" / target.name);
    inputs.insert(inputs.end(), regressions.begin(), regressions.end());
    for (const fs::path& input : inputs) {
        SCOPED_TRACE(input.string());
        const std::vector<uint8_t> bytes = readBytes(input);
        EXPECT_EQ(target.entry(bytes.data(), bytes.size()), "");
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(fuzz::fuzzTargets()),
                         [](const ::testing::TestParamInfo<fuzz::FuzzTarget>& target) { return target.param.name; });

// A folder named for no target would be skipped silently.
TEST(FuzzReplayFolders, EveryFolderNamesATarget) {
    std::set<std::string> names;
    for (const fuzz::FuzzTarget& target : fuzz::fuzzTargets()) names.insert(target.name);
    for (const char* kind : {"corpus", "regressions"}) {
        if (!fs::is_directory(kFuzzDir / kind)) continue;
        for (const auto& entry : fs::directory_iterator(kFuzzDir / kind))
            EXPECT_TRUE(names.count(entry.path().filename().string()))
                << "tests/fuzz/" << kind << "/" << entry.path().filename().string() << " names no fuzz target";
    }
}

}  // namespace
}  // namespace octex
