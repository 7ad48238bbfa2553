// Reading and writing 2D images (PNG and whatever else OpenImageIO knows).
//
// The adapter between octex::Image and OpenImageIO: no OpenImageIO type
// appears here. Pixel values are passed through untouched: no colour-space
// conversion, no alpha premultiplication (PNG and glTF alpha is straight).
#pragma once

#include <string>

#include <vector>

#include "octex/mesh.h"
#include "octex/status.h"
#include "octex/texture_map.h"

namespace octex {

/// Writes `image` to `path` in the format its extension names (".png": PNG,
/// tagged sRGB), through a temporary file in the same directory renamed over
/// `path` when complete: a failure leaves no partial file.
///  - InvalidArgument: an invalid image, or no image format for that name.
///  - Io: the file cannot be created or written.
Status writeImage(const Image& image, const std::string& path);

/// Reads the first image of the file at `path`; rows top to bottom.
///  - Io: the file cannot be opened.
///  - InvalidData: not an image file this build can decode, or corrupt.
///  - Unsupported: not 8 bits per sample (for now), or more than 4 channels.
Result<Image> readImage(const std::string& path);

/// A map decoded for baking, and what its file stored.
struct DecodedMap {
    TextureMap map;
    int channels = 0;        ///< channels in the file (1..4)
    int bitsPerChannel = 0;  ///< 8, 16, 32 ...
    bool isFloat = false;    ///< float samples (EXR, float TIFF): already linear
};

/// Decodes the image at `path` (PNG 8/16-bit, JPEG, EXR, TIFF, ...) into
/// linear float RGBA. When `srgb`, the colour channels of an integer image
/// are decoded from sRGB (float images are linear already); alpha is straight
/// and linear. Errors as readImage, naming the file.
Result<DecodedMap> readTextureMap(const std::string& path, bool srgb);

/// The same from encoded bytes (an image embedded in a .glb or a data URI);
/// `name` is used in messages.
Result<DecodedMap> readTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, bool srgb);

}  // namespace octex
