// Reading and writing 2D images (PNG and whatever else OpenImageIO knows).
//
// The adapter between octex::Image and OpenImageIO: no OpenImageIO type
// appears here. writeImage, readImage and readImageForDiff pass pixel values
// through untouched: no colour-space conversion, no alpha premultiplication
// (PNG and glTF alpha is straight). readTextureMap decodes sRGB to linear;
// writeRenderImage encodes a linear premultiplied render for its format.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "octex/image_diff.h"
#include "octex/mesh.h"
#include "octex/status.h"
#include "octex/texture_map.h"

namespace octex {

/// The bytes of `image` encoded in the format the extension of `name` names
/// (".png": PNG, tagged sRGB). InvalidArgument naming `name`: an invalid
/// image, or no image format for that name.
Result<std::vector<uint8_t>> encodeImage(const Image& image, const std::string& name);

/// encodeImage(image, path) written to `path` through an OutputFile
/// (output_file.h): a failure leaves no partial file.
///  - InvalidArgument: an invalid image, or no image format for that name.
///  - Io: the file cannot be created or written (a full disk included).
Status writeImage(const Image& image, const std::string& path);

/// Encodes a map of linear values (width × height texels of `channels`
/// floats each, row 0 at the top; oct2atlas's baked atlas) in the format the
/// extension of `name` names (any case):
///  - ".png": 8-bit samples (16-bit with `sixteenBit`), the first
///    `srgbChannels` channels sRGB-encoded and the others (data, alpha) as
///    they are, clamped to [0, 1] and rounded (NaN as 0); tagged sRGB when
///    srgbChannels > 0. Alpha is straight, as glTF's. Deflated at zlib
///    level 5, every row with the Up filter (a map's rows are alike).
///  - ".exr": half floats, every channel as it is (linear light).
/// InvalidArgument naming `name`: another extension, channels outside 1..4,
/// srgbChannels outside 0..channels, or a size not positive.
Result<std::vector<uint8_t>> encodeMapImage(const std::string& name, int width, int height, int channels,
                                            const float* values, int srgbChannels, bool sixteenBit = false);

/// Whether encodeRenderImage() takes this name: it ends in ".png" or ".exr",
/// in any case.
bool isRenderImageName(const std::string& name);

/// Encodes a rendered image: `rgba` holds width * height pixels of
/// premultiplied linear RGBA floats, row 0 at the top, alpha the pixel's
/// coverage. By the extension of `name` (any case):
///  - ".png": 8-bit sRGB RGBA: colour un-premultiplied (0 where alpha is 0),
///    clamped to [0,1], sRGB-encoded and rounded; alpha linear, rounded.
///  - ".exr": half-float linear RGBA, premultiplied (the EXR convention).
/// InvalidArgument naming `name`: another extension, or `rgba` not
/// width * height * 4 values (width, height > 0).
Result<std::vector<uint8_t>> encodeRenderImage(const std::string& name, int width, int height,
                                               const std::vector<float>& rgba);

/// encodeRenderImage(path, ...) written to `path` through an OutputFile: a
/// failure leaves no partial file. Errors as encodeRenderImage, and Io when
/// the file cannot be created or written (a full disk included).
Status writeRenderImage(const std::string& path, int width, int height, const std::vector<float>& rgba);

/// An image read for comparison, and how many channels its file had.
struct DiffImage {
    RgbaImage image;
    int channels = 0;  ///< in the file (1..4)
};

/// Reads the first image of the file at `path` as RGBA floats in the image's
/// ENCODED values scaled to [0,1] (no colour decoding): an 8- or 16-bit
/// integer sample is its code over 255 or 65535, a float sample as stored.
/// A grey image fills R, G and B; alpha is 1 when the image has none. Colour
/// and alpha are as stored (straight in a PNG, premultiplied in an EXR).
/// Errors as readImage, except that any sample type is accepted.
Result<DiffImage> readImageForDiff(const std::string& path);

/// Reads the first image of the file at `path`; rows top to bottom. Every
/// reader here checks the encoded bytes before decoding: a PNG must run
/// through its IEND chunk with every chunk's CRC right and a JPEG to its
/// end-of-image marker (a JPEG cut short otherwise decodes grey-filled without
/// an error, and libpng would print its own line on stderr).
///  - Io: the file cannot be opened, or is a directory.
///  - InvalidData: not a regular file (a device, FIFO or socket), not an image
///    file this build can decode, truncated or corrupt.
///  - Unsupported: not 8 bits per sample (for now), or more than 4 channels.
/// Messages are one line starting with `path: `.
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

/// The same from encoded bytes (an image embedded in a .glb or a data URI):
/// the format is recognised by the bytes' signature, else by `mimeType`
/// ("image/png", ...; may be empty). `name` is used in messages.
Result<DecodedMap> readTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, bool srgb,
                                  const std::string& mimeType = "");

/// Decodes every pixel of the map at `path` (or held in `encoded`) as
/// readTextureMap does, a band of rows at a time, keeping none of them: Ok
/// exactly when readTextureMap would succeed, with the same errors. For
/// readers that decode through another path (oct-render --uv's TextureSystem),
/// so a bad map is refused the same way everywhere.
Status checkTextureMap(const std::string& path);
Status checkTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, const std::string& mimeType = "");

}  // namespace octex
