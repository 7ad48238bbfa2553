// Probing a 2D image's size and sample format without decoding its pixels,
// for sizing octree textures against the maps they replace (oct-info
// --compare-2d). No OpenImageIO type appears here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "octex/status.h"

namespace octex {

/// What an image file holds, from its header alone.
struct ImageProbe {
    int width = 0;
    int height = 0;
    int channels = 0;
    int bitsPerChannel = 0;    ///< bits of the (widest) sample type: 8 for 8-bit PNG, 16, 32 (float EXR), ...
    uint64_t bytesOnDisk = 0;  ///< the file's size, or the encoded byte count of an in-memory image
    std::string format;        ///< the reader's format name ("png", "jpeg", "openexr", ...)

    /// width × height × channels × bytes per channel: the image decoded, unpadded.
    uint64_t rawBytes() const {
        return uint64_t(width) * uint64_t(height) * uint64_t(channels) * uint64_t((bitsPerChannel + 7) / 8);
    }
};

/// Reads the header of the first image in the file at `path`.
///  - Io: the file cannot be opened, or is a directory.
///  - InvalidData: not a regular file (a device, FIFO or socket: never
///    opened), not an image this build can decode (or a corrupt header), or
///    not a 2D image of positive size.
/// Messages start with `path: `.
Result<ImageProbe> probeImage(const std::string& path);

/// The same for an encoded image held in memory (an embedded glTF image):
/// nothing is written to disk. `name` is used in messages only; `mimeType`
/// ("image/png", ...; may be empty) is a hint, the bytes' signature wins.
///  - InvalidData: empty, not an image this build can decode, or not 2D.
Result<ImageProbe> probeImage(const std::vector<uint8_t>& encoded, const std::string& name,
                              const std::string& mimeType = "");

}  // namespace octex
