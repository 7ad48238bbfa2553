// The OpenImageIO adapter (DESIGN.md §10: OIIO types stay in this file).
#include "octex/image_io.h"
#include "octex/channels.h"
#include "octex/file_mode.h"

#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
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


}  // namespace

Status writeImage(const Image& image, const std::string& path) {
    OCTEX_RETURN_IF_ERROR(validateImage(image).withContext(path));
    takeGlobalError();
    // The plugin is picked from the final name; the bytes go to a temporary.
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
    if (!out) {
        takeGlobalError();
        return invalidArgument(path + ": no image format for this file name");
    }

    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return ioError(path + ": is a directory");
    const size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    std::string pattern = dir + "." + base + ".tmp." + std::to_string(static_cast<long>(::getpid())) + ".XXXXXX";
    std::vector<char> temp(pattern.begin(), pattern.end());
    temp.push_back('\0');
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) return ioError(path + ": cannot create a temporary file: " + std::strerror(errno));
    const std::string tempPath = temp.data();
    const bool chmodOk = ::fchmod(fd, newFileMode()) == 0;
    const int chmodErr = errno;
    ::close(fd);
    if (!chmodOk) {
        ::unlink(tempPath.c_str());
        return ioError(path + ": cannot create a temporary file: " + std::strerror(chmodErr));
    }

    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha: write the bytes as they are
    auto fail = [&](const std::string& what) {
        std::string message = orUnknown(out->geterror());
        takeGlobalError();
        out.reset();
        ::unlink(tempPath.c_str());
        return ioError(path + ": " + what + ": " + message);
    };
    if (!out->open(tempPath, spec)) return fail("cannot create");
    if (!out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data())) return fail("cannot write");
    if (!out->close()) return fail("cannot write");
    out.reset();
    if (std::rename(tempPath.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tempPath.c_str());
        return ioError(path + ": cannot rename the temporary file: " + std::strerror(err));
    }
    return Status::ok();
}

namespace {

// Opens an image for reading, from `path` or (when `memory` is given) from
// encoded bytes, telling "cannot open" (the system) apart from "cannot
// decode" (the data), and checks it is a 2D image of 1 to 4 channels of a
// sane size. Alpha is never premultiplied.
Result<std::unique_ptr<OIIO::ImageInput>> openImageInput(const std::string& path,
                                                         OIIO::Filesystem::IOMemReader* memory) {
    if (!memory) {
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) return ioError(path + ": cannot open: " + std::strerror(errno));
        std::fclose(f);
        struct stat st;
        if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return ioError(path + ": is a directory");
    }
    takeGlobalError();
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // no premultiplication on read
    if (memory) config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &memory);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path, &config);
    if (!in) return invalidData(path + ": cannot decode the image: " + orUnknown(takeGlobalError()));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 1 || spec.nchannels > 4)
        return Status(Errc::Unsupported, path + ": " + std::to_string(spec.nchannels) +
                                             " channels are not supported (1 to 4)");
    if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1)
        return invalidData(path + ": image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                           " is not a 2D image");
    const uint64_t samples = static_cast<uint64_t>(spec.width) * static_cast<uint64_t>(spec.height) * 4;
    if (samples > (uint64_t{1} << 32))
        return Status(Errc::LimitExceeded, path + ": image of " + std::to_string(spec.width) + "x" +
                                               std::to_string(spec.height) + " is too large");
    return in;
}

Result<DecodedMap> decodeMap(const std::string& name, OIIO::Filesystem::IOMemReader* memory, bool srgb) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OIIO::ImageInput> in, openImageInput(name, memory));
    const OIIO::ImageSpec& spec = in->spec();
    DecodedMap out;
    out.channels = spec.nchannels;
    out.bitsPerChannel = int(spec.format.size() * 8);
    out.isFloat = spec.format.is_floating_point();
    std::vector<float> file(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, file.data())) {
        std::string message = orUnknown(in->geterror());
        takeGlobalError();
        return invalidData(name + ": cannot decode the image: " + message);
    }
    TextureMap& map = out.map;
    map.width = spec.width;
    map.height = spec.height;
    map.texels.resize(size_t(map.width) * size_t(map.height) * 4);
    const int n = spec.nchannels;
    const bool hasAlpha = n == 2 || n == 4;
    const int colour = hasAlpha ? n - 1 : n;
    const bool decode = srgb && !out.isFloat;
    for (size_t t = 0; t < size_t(map.width) * size_t(map.height); ++t) {
        const float* src = &file[t * size_t(n)];
        float* dst = &map.texels[t * 4];
        for (int c = 0; c < 3; ++c) {
            const float v = src[colour == 1 ? 0 : std::min(c, colour - 1)];
            dst[c] = decode ? srgbToLinear(v) : v;
        }
        dst[3] = hasAlpha ? src[n - 1] : 1.0f;
    }
    return out;
}

}  // namespace

Result<DecodedMap> readTextureMap(const std::string& path, bool srgb) { return decodeMap(path, nullptr, srgb); }

Result<DecodedMap> readTextureMap(const std::vector<uint8_t>& encoded, const std::string& name, bool srgb) {
    OIIO::Filesystem::IOMemReader memory(encoded.data(), encoded.size());
    return decodeMap(name, &memory, srgb);
}

Result<Image> readImage(const std::string& path) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OIIO::ImageInput> in, openImageInput(path, nullptr));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.format != OIIO::TypeDesc::UINT8)
        return Status(Errc::Unsupported,
                      path + ": " + std::string(spec.format.c_str()) + " samples are not supported (8-bit only)");
    Image image(spec.width, spec.height, spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
        std::string message = orUnknown(in->geterror());
        takeGlobalError();
        return invalidData(path + ": cannot decode the image: " + message);
    }
    in->close();
    return image;
}

}  // namespace octex
