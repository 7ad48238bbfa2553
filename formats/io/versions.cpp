// The release and format version strings.
#include "octex/versions.h"

#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/version.h"

namespace octex {

const char* toString(TextureFormat f) { return f == TextureFormat::Octr ? "octr" : "oct"; }

const char* octexVersion() { return OCTEX_VERSION_STRING; }

std::string formatVersion(uint16_t major, uint16_t minor) {
    return std::to_string(major) + "." + std::to_string(minor);
}

std::string formatVersion(TextureFormat format) {
    return format == TextureFormat::Octr ? formatVersion(kOctrVersionMajor, kOctrVersionMinor)
                                         : formatVersion(kOctVersionMajor, kOctVersionMinor);
}

}  // namespace octex
