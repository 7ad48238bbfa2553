#include "encoded_image.h"

#include <array>
#include <cstring>

namespace octex::detail {
namespace {

bool startsWith(const uint8_t* bytes, size_t size, const char* magic, size_t n) {
    return size >= n && std::memcmp(bytes, magic, n) == 0;
}

const char kPngSignature[] = "\x89PNG\r\n\x1a\n";
const char kJpegSignature[] = "\xff\xd8\xff";

uint32_t bigEndian32(const uint8_t* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

/// CRC-32 as PNG defines it (ISO 3309: reflected polynomial 0xEDB88320).
uint32_t crc32(const uint8_t* p, size_t n) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

Status checkPng(const uint8_t* b, size_t size, const std::string& name) {
    auto damaged = [&](const std::string& why) { return invalidData(name + ": truncated or damaged PNG: " + why); };
    size_t pos = 8;
    while (size - pos >= 12) {
        const uint32_t length = bigEndian32(b + pos);
        const std::string type(reinterpret_cast<const char*>(b + pos + 4), 4);
        if (length > 0x7FFFFFFFu || length > size - pos - 12)
            return damaged("chunk '" + type + "' at byte " + std::to_string(pos) + " ends past the end of the data");
        if (crc32(b + pos + 4, size_t(length) + 4) != bigEndian32(b + pos + 8 + length))
            return damaged("chunk '" + type + "' at byte " + std::to_string(pos) + " fails its CRC");
        if (type == "IEND") return Status::ok();
        pos += 12 + size_t(length);
    }
    return damaged("the data ends before the IEND chunk");
}

bool isRestartMarker(uint8_t m) { return m >= 0xD0 && m <= 0xD7; }

Status checkJpeg(const uint8_t* b, size_t size, const std::string& name) {
    const Status truncated = invalidData(name + ": truncated JPEG: the data ends before its end-of-image marker");
    size_t pos = 2;  // after SOI
    for (;;) {
        // The next marker: 0xFF, fill bytes (0xFF), the marker code. Bytes
        // before it are skipped, as libjpeg skips them.
        while (pos < size && b[pos] != 0xFF) ++pos;
        while (pos < size && b[pos] == 0xFF) ++pos;
        if (pos >= size) return truncated;
        const uint8_t marker = b[pos++];
        if (marker == 0xD9) return Status::ok();                                    // EOI
        if (marker == 0x00 || marker == 0x01 || isRestartMarker(marker)) continue;  // no length
        if (size - pos < 2) return truncated;
        const size_t length = size_t(b[pos]) << 8 | b[pos + 1];
        if (length < 2 || length > size - pos) return truncated;
        pos += length;
        if (marker == 0xDA) {  // SOS: entropy-coded data up to the next marker other than RSTn
            while (pos + 1 < size &&
                   !(b[pos] == 0xFF && b[pos + 1] != 0x00 && b[pos + 1] != 0xFF && !isRestartMarker(b[pos + 1])))
                ++pos;
            if (pos + 1 >= size) return truncated;
        }
    }
}

}  // namespace

std::string encodedImageExtension(const uint8_t* b, size_t size, const std::string& mimeType) {
    if (startsWith(b, size, kPngSignature, 8)) return ".png";
    if (startsWith(b, size, kJpegSignature, 3)) return ".jpg";
    if (startsWith(b, size, "v/1\x01", 4)) return ".exr";
    if (startsWith(b, size, "II*\0", 4) || startsWith(b, size, "MM\0*", 4)) return ".tif";
    if (startsWith(b, size, "RIFF", 4) && size >= 12 && std::memcmp(b + 8, "WEBP", 4) == 0) return ".webp";
    if (startsWith(b, size, "BM", 2)) return ".bmp";
    if (startsWith(b, size, "GIF8", 4)) return ".gif";
    if (startsWith(b, size, "#?", 2)) return ".hdr";
    if (mimeType == "image/jpeg") return ".jpg";
    if (mimeType == "image/webp") return ".webp";
    if (mimeType == "image/ktx2") return ".ktx2";
    return ".png";
}

Status checkEncodedImage(const uint8_t* bytes, size_t size, const std::string& name) {
    if (startsWith(bytes, size, kPngSignature, 8)) return checkPng(bytes, size, name);
    if (startsWith(bytes, size, kJpegSignature, 3)) return checkJpeg(bytes, size, name);
    return Status::ok();
}

}  // namespace octex::detail
