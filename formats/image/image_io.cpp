// The OpenImageIO adapter (DESIGN.md §10: OIIO types stay in this file).
#include "octex/image_io.h"
#include "encoded_image.h"
#include "octex/channels.h"
#include "octex/output_file.h"
#include "regular_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <vector>

namespace octex {
namespace {

// OIIO keeps a per-thread global error message; drop it so the next failure's
// message is its own.
std::string takeGlobalError() { return OIIO::geterror(); }

std::string orUnknown(std::string message) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    if (const size_t nl = message.find('\n'); nl != std::string::npos) message.resize(nl);
    return message.empty() ? "unknown error" : message;
}

// Encodes one image of `spec` from `pixels` (of `pixelType`) in memory, in the
// format the extension of `name` names.
Result<std::vector<uint8_t>> encode(const std::string& name, const OIIO::ImageSpec& spec, OIIO::TypeDesc pixelType,
                                    const void* pixels) {
    takeGlobalError();
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(name);
    if (!out || !out->supports("ioproxy")) {
        takeGlobalError();
        return invalidArgument(name + ": no image format for this file name");
    }
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    if (!out->set_ioproxy(&memory) || !out->open(name, spec) || !out->write_image(pixelType, pixels) || !out->close()) {
        const std::string message = orUnknown(out->geterror());
        takeGlobalError();
        return Status(Errc::Internal, name + ": cannot encode the image: " + message);
    }
    return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

Status writeEncoded(const std::string& path, const Result<std::vector<uint8_t>>& bytes) {
    if (!bytes) return bytes.status();
    return writeFileAtomically(path, bytes->data(), bytes->size());
}

// The lower-case extension of the file name in `path` (after its last '.'), or "".
std::string lowerExtension(const std::string& path) {
    const size_t slash = path.rfind('/');
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext;
}

constexpr int kMapPngLevel = 5;
constexpr int kMapPngFilterUp = 0x20;  // libpng's PNG_FILTER_UP

// A finite value clamped to [0, 1]; NaN becomes 0.
float unitClamp(float v) { return v > 0.0f ? std::min(v, 1.0f) : 0.0f; }

uint8_t toByte(float v) { return uint8_t(std::lround(unitClamp(v) * 255.0f)); }

}  // namespace

Result<std::vector<uint8_t>> encodeImage(const Image& image, const std::string& name) {
    OCTEX_RETURN_IF_ERROR(validateImage(image).withContext(name));
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha: write the bytes as they are
    return encode(name, spec, OIIO::TypeDesc::UINT8, image.pixels.data());
}

Status writeImage(const Image& image, const std::string& path) { return writeEncoded(path, encodeImage(image, path)); }

Result<std::vector<uint8_t>> encodeMapImage(const std::string& name, int width, int height, int channels,
                                            const float* values, int srgbChannels, bool sixteenBit) {
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || srgbChannels < 0 || srgbChannels > channels)
        return invalidArgument(name + ": a map of " + std::to_string(width) + "x" + std::to_string(height) + ", " +
                               std::to_string(channels) + " channels (" + std::to_string(srgbChannels) +
                               " sRGB) cannot be encoded");
    const size_t samples = size_t(width) * size_t(height) * size_t(channels);
    const std::string ext = lowerExtension(name);
    if (ext == "png") {
        const float top = sixteenBit ? 65535.0f : 255.0f;
        std::vector<uint16_t> wide(sixteenBit ? samples : 0);
        std::vector<uint8_t> narrow(sixteenBit ? 0 : samples);
        const size_t rowSamples = size_t(width) * size_t(channels);
        tbb::parallel_for(size_t(0), size_t(height), [&](size_t row) {
            for (size_t i = row * rowSamples; i < (row + 1) * rowSamples; ++i) {
                const float v = int(i % size_t(channels)) < srgbChannels ? linearToSrgb(unitClamp(values[i]))
                                                                         : unitClamp(values[i]);
                const long q = std::lround(unitClamp(v) * top);
                if (sixteenBit)
                    wide[i] = uint16_t(q);
                else
                    narrow[i] = uint8_t(q);
            }
        });
        const OIIO::TypeDesc type = sixteenBit ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
        OIIO::ImageSpec spec(width, height, channels, type);
        if (srgbChannels > 0) spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha: write the samples as they are
        // zlib level 5 and every row filtered Up: on FlightHelmet's atlas half the time of
        // libpng's defaults (level 6, a filter chosen per row) for a file 0.5 % larger.
        spec.attribute("png:compressionLevel", kMapPngLevel);
        spec.attribute("png:filter", kMapPngFilterUp);
        return encode(name, spec, type,
                      sixteenBit ? static_cast<const void*>(wide.data()) : static_cast<const void*>(narrow.data()));
    }
    if (ext == "exr") {
        OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::HALF);
        spec.attribute("oiio:ColorSpace", "lin_rec709");
        return encode(name, spec, OIIO::TypeDesc::FLOAT, values);
    }
    return invalidArgument(name + ": cannot write a map with this file name (.png or .exr)");
}

bool isRenderImageName(const std::string& name) {
    const std::string ext = lowerExtension(name);
    return ext == "png" || ext == "exr";
}

Result<std::vector<uint8_t>> encodeRenderImage(const std::string& name, int width, int height,
                                               const std::vector<float>& rgba) {
    if (width <= 0 || height <= 0 || rgba.size() != size_t(width) * size_t(height) * 4)
        return invalidArgument(name + ": render image of " + std::to_string(width) + "x" + std::to_string(height) +
                               " has " + std::to_string(rgba.size()) + " values, not width*height*4");
    const std::string ext = lowerExtension(name);
    if (ext == "png") {
        std::vector<uint8_t> bytes(rgba.size());
        for (size_t p = 0; p < rgba.size(); p += 4) {
            const float alpha = unitClamp(rgba[p + 3]);
            for (size_t c = 0; c < 3; ++c) {
                const float straight = alpha > 0.0f ? rgba[p + c] / alpha : 0.0f;
                bytes[p + c] = toByte(linearToSrgb(unitClamp(straight)));
            }
            bytes[p + 3] = toByte(alpha);
        }
        OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1);  // the bytes are straight already
        return encode(name, spec, OIIO::TypeDesc::UINT8, bytes.data());
    }
    if (ext == "exr") {
        OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::HALF);
        spec.attribute("oiio:ColorSpace", "lin_rec709");
        return encode(name, spec, OIIO::TypeDesc::FLOAT, rgba.data());
    }
    return invalidArgument(name + ": cannot write a render image with this file name (.png or .exr)");
}

Status writeRenderImage(const std::string& path, int width, int height, const std::vector<float>& rgba) {
    return writeEncoded(path, encodeRenderImage(path, width, height, rgba));
}

namespace {

// An image opened for reading from encoded bytes in memory, with what it reads.
struct OpenedImage {
    std::vector<uint8_t> fileBytes;  // a file's bytes; empty when the caller's bytes are read
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;
    std::unique_ptr<OIIO::ImageInput> in;
};

// Opens `size` encoded bytes for reading: OpenImageIO picks its reader by the
// extension of `oiioName`; messages name `name`. The bytes are checked first
// (encoded_image.h: a truncated JPEG or PNG never reaches its decoder), then
// that they are a 2D image of 1 to 4 channels of a sane size. Alpha is never
// premultiplied. The bytes must outlive the result.
Result<OpenedImage> openEncoded(const uint8_t* bytes, size_t size, const std::string& oiioName,
                                const std::string& name) {
    OCTEX_RETURN_IF_ERROR(detail::checkEncodedImage(bytes, size, name));
    OpenedImage opened;
    opened.memory = std::make_unique<OIIO::Filesystem::IOMemReader>(bytes, size);
    OIIO::Filesystem::IOMemReader* memory = opened.memory.get();
    takeGlobalError();
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // no premultiplication on read
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &memory);
    opened.in = OIIO::ImageInput::open(oiioName, &config);
    if (!opened.in) return invalidData(name + ": cannot decode the image: " + orUnknown(takeGlobalError()));
    const OIIO::ImageSpec& spec = opened.in->spec();
    if (spec.nchannels < 1 || spec.nchannels > 4)
        return Status(Errc::Unsupported,
                      name + ": " + std::to_string(spec.nchannels) + " channels are not supported (1 to 4)");
    if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1)
        return invalidData(name + ": image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                           " is not a 2D image");
    const uint64_t samples = static_cast<uint64_t>(spec.width) * static_cast<uint64_t>(spec.height) * 4;
    if (samples > (uint64_t{1} << 32))
        return Status(Errc::LimitExceeded, name + ": image of " + std::to_string(spec.width) + "x" +
                                               std::to_string(spec.height) + " is too large");
    return opened;
}

// Opens the image file at `path`: read whole (after checking it is a regular
// file, telling "cannot open", the system, apart from "cannot decode", the
// data), then as openEncoded with the file's own name.
Result<OpenedImage> openImageInput(const std::string& path) {
    OCTEX_RETURN_IF_ERROR(detail::requireRegularFile(path).withContext(path));
    std::ifstream file(path, std::ios::binary);
    if (!file) return ioError(path + ": cannot open: " + std::strerror(errno));
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (file.bad()) return ioError(path + ": cannot read: " + std::strerror(errno));
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openEncoded(bytes.data(), bytes.size(), path, path));
    opened.fileBytes = std::move(bytes);  // moving keeps the buffer the reader reads
    return opened;
}

// Opens encoded bytes held in memory (an embedded map), named for OpenImageIO
// by their signature (or `mimeType`).
Result<OpenedImage> openImageInput(const std::vector<uint8_t>& encoded, const std::string& name,
                                   const std::string& mimeType) {
    if (encoded.empty()) return invalidData(name + ": empty image data");
    return openEncoded(encoded.data(), encoded.size(),
                       "embedded" + detail::encodedImageExtension(encoded.data(), encoded.size(), mimeType), name);
}

Status decodeFailure(OIIO::ImageInput& in, const std::string& name) {
    std::string message = orUnknown(in.geterror());
    takeGlobalError();
    return invalidData(name + ": cannot decode the image: " + message);
}

Result<DecodedMap> decodeMap(OpenedImage opened, const std::string& name, bool srgb) {
    OIIO::ImageInput& in = *opened.in;
    const OIIO::ImageSpec& spec = in.spec();
    DecodedMap out;
    out.channels = spec.nchannels;
    out.bitsPerChannel = int(spec.format.size() * 8);
    out.isFloat = spec.format.is_floating_point();
    std::vector<float> file(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, file.data())) return decodeFailure(in, name);
    TextureMap& map = out.map;
    map.width = spec.width;
    map.height = spec.height;
    map.texels.resize(size_t(map.width) * size_t(map.height) * 4);
    const int n = spec.nchannels;
    const bool hasAlpha = n == 2 || n == 4;
    const int colour = hasAlpha ? n - 1 : n;
    const bool decode = srgb && !out.isFloat;
    // 8-bit samples take 256 values: their sRGB decoding from a table, made of
    // the very floats OIIO converted the codes to (so the same bits as decoding each).
    std::array<float, 256> table{};
    const bool tabled = decode && spec.format == OIIO::TypeDesc::UINT8;
    if (tabled) {
        std::array<uint8_t, 256> codes{};
        for (int c = 0; c < 256; ++c) codes[size_t(c)] = uint8_t(c);
        OIIO::convert_pixel_values(OIIO::TypeDesc::UINT8, codes.data(), OIIO::TypeDesc::FLOAT, table.data(), 256);
        for (float& v : table) v = srgbToLinear(v);
    }
    const auto linear = [&](float v) {
        if (tabled) return table[size_t(std::lround(v * 255.0f))];
        return decode ? srgbToLinear(v) : v;
    };
    for (size_t t = 0; t < size_t(map.width) * size_t(map.height); ++t) {
        const float* src = &file[t * size_t(n)];
        float* dst = &map.texels[t * 4];
        for (int c = 0; c < 3; ++c) dst[c] = linear(src[colour == 1 ? 0 : std::min(c, colour - 1)]);
        dst[3] = hasAlpha ? src[n - 1] : 1.0f;
    }
    return out;
}

// Decodes every row of an opened image, a band at a time, keeping none.
Status decodeAllRows(OpenedImage opened, const std::string& name) {
    OIIO::ImageInput& in = *opened.in;
    const OIIO::ImageSpec& spec = in.spec();
    constexpr int kBand = 64;
    std::vector<float> band(size_t(spec.width) * size_t(spec.nchannels) * kBand);
    for (int y = spec.y; y < spec.y + spec.height; y += kBand) {
        const int end = std::min(y + kBand, spec.y + spec.height);
        if (!in.read_scanlines(0, 0, y, end, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, band.data()))
            return decodeFailure(in, name);
    }
    return Status::ok();
}

}  // namespace

Result<DecodedMap> readTextureMap(const std::string& path, bool srgb) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(path));
    return decodeMap(std::move(opened), path, srgb);
}

Result<DecodedMap> readTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, bool srgb,
                                  const std::string& mimeType) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(encoded, name, mimeType));
    return decodeMap(std::move(opened), name, srgb);
}

Status checkTextureMap(const std::string& path) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(path));
    return decodeAllRows(std::move(opened), path);
}

Status checkTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, const std::string& mimeType) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(encoded, name, mimeType));
    return decodeAllRows(std::move(opened), name);
}

Result<Image> readImage(const std::string& path) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(path));
    OIIO::ImageInput& in = *opened.in;
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.format != OIIO::TypeDesc::UINT8)
        return Status(Errc::Unsupported,
                      path + ": " + std::string(spec.format.c_str()) + " samples are not supported (8-bit only)");
    Image image(spec.width, spec.height, spec.nchannels);
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.pixels.data()))
        return decodeFailure(in, path);
    return image;
}

Result<DiffImage> readImageForDiff(const std::string& path) {
    OCTEX_ASSIGN_OR_RETURN(OpenedImage opened, openImageInput(path));
    OIIO::ImageInput& in = *opened.in;
    const OIIO::ImageSpec& spec = in.spec();
    const int n = spec.nchannels;
    // OIIO converts integer samples to float as code / (2^bits - 1) and keeps
    // float samples as stored: the encoded values scaled to [0,1].
    std::vector<float> file(size_t(spec.width) * size_t(spec.height) * size_t(n));
    if (!in.read_image(0, 0, 0, n, OIIO::TypeDesc::FLOAT, file.data())) return decodeFailure(in, path);
    DiffImage out;
    out.channels = n;
    out.image.width = spec.width;
    out.image.height = spec.height;
    out.image.rgba.resize(size_t(spec.width) * size_t(spec.height) * 4);
    const bool hasAlpha = n == 2 || n == 4;
    const int colour = hasAlpha ? n - 1 : n;
    for (size_t t = 0; t < size_t(spec.width) * size_t(spec.height); ++t) {
        const float* src = &file[t * size_t(n)];
        float* dst = &out.image.rgba[t * 4];
        for (int c = 0; c < 3; ++c) dst[c] = src[colour == 1 ? 0 : std::min(c, colour - 1)];
        dst[3] = hasAlpha ? src[n - 1] : 1.0f;
    }
    return out;
}

}  // namespace octex
