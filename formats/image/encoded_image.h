// What encoded image bytes are, before any decoder sees them. Private to formats.
//
// OpenImageIO picks its reader from a file name's extension, so bytes held in
// memory (a map embedded in a .glb or a data URI) need a name that says what
// they are. And two decoders misbehave on damaged files where octex must
// refuse them cleanly: libjpeg fills a JPEG cut short with grey and reports
// nothing, and OpenImageIO's PNG reader lets libpng print its own
// "libpng error:" line on stderr for a PNG cut short or with a damaged chunk.
// checkEncodedImage finds both before decoding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "octex/status.h"

namespace octex::detail {

/// The extension (".png", ".jpg", ".exr", ".tif", ".webp", ".bmp", ".gif",
/// ".hdr", ".ktx2") naming the format of `size` encoded bytes: from their
/// signature, else from `mimeType` ("image/jpeg", ...), else ".png".
std::string encodedImageExtension(const uint8_t* bytes, size_t size, const std::string& mimeType);

/// Ok unless the bytes are a PNG or a JPEG (by signature) that is incomplete:
///  - PNG: the chunks from the signature to IEND, each within the data and
///    with a matching CRC-32;
///  - JPEG: the marker segments, and the entropy-coded data after each start
///    of scan, up to the end-of-image marker (EOI).
/// InvalidData naming `name`: "truncated or damaged PNG (...)" / "truncated
/// JPEG: no end-of-image marker". Other formats are left to their decoder.
Status checkEncodedImage(const uint8_t* bytes, size_t size, const std::string& name);

}  // namespace octex::detail
