// The fuzz targets' entry functions (tests/fuzz/README.md): any bytes in, one
// parser exercised. The libFuzzer targets (tests/fuzz/NAME_fuzz.cpp, built
// with OCTEX_FUZZ) and the unit test that replays tests/fuzz/corpus/ and
// tests/fuzz/regressions/ in the normal build (tests/unit/fuzz_replay_test.cpp)
// call the same functions, so an input that once crashed a target is run by
// `make test` too.
//
// A malformed input is expected: its error Status is dropped. What an entry
// reports is a broken promise of the API on an input the parser accepted
// (e.g. a camera that does not read back from its canonical JSON): an empty
// string when there is none. A crash, hang or sanitizer report is the bug the
// fuzzer looks for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace octex::fuzz {

/// readOct over the bytes (a 64 MiB tree limit), then look-ups of the tree
/// read: nearest, smooth, quartic and minified, at points over its root cube.
std::string readOctBytes(const uint8_t* data, size_t size);

/// OctrFile::fromBytes over the bytes (tiles of at most 16 MiB, a 4 MiB
/// cache), then every tile decoded (tileInfo, at most the first 4096),
/// verifyAllTiles, the look-ups of readOctBytes, and toOctree.
std::string readOctrBytes(const uint8_t* data, size_t size);

/// The bytes written to a file of a private temporary folder and loaded with
/// loadScene posed at 0.5 s, then, when that loads, subdivided (Catmull-Clark,
/// level 1, on the limit surface). The file is model.gltf (glTF JSON or .glb) when
/// they begin with "glTF" or, after white space, '{'; model.obj otherwise.
std::string loadModelBytes(const uint8_t* data, size_t size);

/// parseCamera over the bytes; an accepted camera must read back from its
/// canonical JSON (cameraJson) to the same JSON.
std::string parseCameraBytes(const uint8_t* data, size_t size);

/// oct-sample's PointReader over the bytes, as text lines and as binary
/// points, in chunks of 7 points, reading 13 bytes at a time.
std::string readPointBytes(const uint8_t* data, size_t size);

/// One fuzz target: its name (its corpus folder, tests/fuzz/corpus/NAME) and
/// its entry function.
struct FuzzTarget {
    const char* name;
    std::string (*entry)(const uint8_t* data, size_t size);
};

/// Every target, in the order above.
const std::vector<FuzzTarget>& fuzzTargets();

}  // namespace octex::fuzz
