// Reading and writing 2D images (PNG and whatever else OpenImageIO knows).
//
// The adapter between octex::Image and OpenImageIO: no OpenImageIO type
// appears here. Pixel values are passed through untouched: no colour-space
// conversion, no alpha premultiplication (PNG and glTF alpha is straight).
#pragma once

#include <string>

#include "octex/mesh.h"
#include "octex/status.h"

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

}  // namespace octex
