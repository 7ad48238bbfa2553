// TextureFile: a texture file open for look-ups, .oct or .octr, with its metadata
// (opened by openTextureFile, texture_file.h; OctrFile is one).
#pragma once

#include <cstdint>
#include <string>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/versions.h"

namespace octex {

/// What opening a .oct for minification did to its tree in memory
/// (TextureOpenOptions::minify).
struct OctMinification {
    uint64_t flagsChanged = 0;                       ///< nodes whose flags orNormalFlagsUp() changed
    uint64_t mipValuesComputed = 0;                  ///< mip values computeMipValues() added
    double bleedTolerance = kDefaultBleedTolerance;  ///< the validity rule's (bleedToleranceOf the metadata)
};

/// A texture file open for look-ups: a .oct read whole or a .octr read by tiles.
class TextureFile : public TextureAccess {
public:
    virtual TextureFormat format() const = 0;
    /// The metadata JSON as stored (.oct SPEC §4).
    virtual const std::string& metadata() const = 0;
    /// A .oct opened with TextureOpenOptions::minify: what was done in memory; nullptr otherwise.
    virtual const OctMinification* minification() const { return nullptr; }
};

}  // namespace octex
