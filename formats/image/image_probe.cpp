// Image headers through OpenImageIO, pixels never decoded (see image_probe.h).
// Like image_io.cpp, this file is an OpenImageIO adapter: no OIIO type leaves it.
#include "octex/image_probe.h"

#include "encoded_image.h"
#include "regular_file.h"

#include <sys/stat.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace octex {
namespace {

// OIIO keeps a per-thread global error message; taking it clears it.
std::string takeGlobalError() { return OIIO::geterror(); }

std::string firstLine(std::string message) {
    if (const size_t nl = message.find('\n'); nl != std::string::npos) message.resize(nl);
    while (!message.empty() && (message.back() == ' ' || message.back() == '\r')) message.pop_back();
    return message.empty() ? "unknown error" : message;
}

Result<ImageProbe> fromSpec(const OIIO::ImageInput& in, const std::string& name) {
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels <= 0)
        return invalidData(name + ": image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                           " with " + std::to_string(spec.nchannels) + " channels is not a 2D image");
    ImageProbe probe;
    probe.width = spec.width;
    probe.height = spec.height;
    probe.channels = spec.nchannels;
    // Per-channel formats (EXR): count the widest, as a decoder would store them.
    size_t sampleBytes = spec.format.size();
    for (const OIIO::TypeDesc& t : spec.channelformats) sampleBytes = std::max(sampleBytes, t.size());
    probe.bitsPerChannel = int(sampleBytes * 8);
    // Fewer bits than the storage type (a 1-, 2- or 4-bit PNG, a 10-bit DPX):
    // still decoded into whole bytes, so the storage type is what counts.
    probe.format = in.format_name();
    return probe;
}

}  // namespace

Result<ImageProbe> probeImage(const std::string& path) {
    OCTEX_RETURN_IF_ERROR(detail::requireRegularFile(path).withContext(path));
    uint64_t size = 0;
    {
        // Tell "cannot open" (the system) apart from "cannot decode" (the data).
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) return ioError(path + ": cannot open: " + std::strerror(errno));
        struct stat st;
        const bool statOk = ::fstat(fileno(f), &st) == 0;
        const int err = errno;
        std::fclose(f);
        if (!statOk) return ioError(path + ": cannot stat: " + std::strerror(err));
        size = uint64_t(st.st_size);
    }
    takeGlobalError();
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) return invalidData(path + ": cannot decode the image: " + firstLine(takeGlobalError()));
    Result<ImageProbe> probe = fromSpec(*in, path);
    in->close();
    takeGlobalError();
    if (probe) probe->bytesOnDisk = size;
    return probe;
}

Result<ImageProbe> probeImage(const std::vector<uint8_t>& encoded, const std::string& name,
                              const std::string& mimeType) {
    if (encoded.empty()) return invalidData(name + ": empty image data");
    takeGlobalError();
    OIIO::Filesystem::IOMemReader proxy(encoded.data(), encoded.size());
    std::unique_ptr<OIIO::ImageInput> in =
        OIIO::ImageInput::open("embedded" + detail::encodedImageExtension(encoded.data(), encoded.size(), mimeType),
                               nullptr, &proxy);
    if (!in) return invalidData(name + ": cannot decode the image: " + firstLine(takeGlobalError()));
    Result<ImageProbe> probe = fromSpec(*in, name);
    in->close();
    in.reset();  // before the proxy it reads from goes away
    takeGlobalError();
    if (probe) probe->bytesOnDisk = encoded.size();
    return probe;
}

}  // namespace octex
