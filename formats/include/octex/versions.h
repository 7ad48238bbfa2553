// Every version string octex prints or stores, built in one place: the release
// (tools' --version, "history" entries, the glTF generator) and the format
// versions "MAJOR.MINOR" (--version, oct-info, a reader's refusal of a newer
// major version).
#pragma once

#include <cstdint>
#include <string>

namespace octex {

/// The two texture container formats.
enum class TextureFormat : uint8_t {
    Oct = 0,   ///< the depth-first editing file, read whole into memory
    Octr = 1,  ///< the tiled render file, tiles loaded on demand
};

/// "oct" or "octr".
const char* toString(TextureFormat f);

/// The octex release, OCTEX_VERSION_STRING (the CMake project version).
const char* octexVersion();

/// A format version as printed: "MAJOR.MINOR".
std::string formatVersion(uint16_t major, uint16_t minor);

/// The version of `format` this library writes (and reads up to): "1.0".
std::string formatVersion(TextureFormat format);

}  // namespace octex
