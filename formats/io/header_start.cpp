// The shared start of the .oct and .octr headers: one encoding, one decoding with its checks.
#include "header_start.h"

#include <cstring>
#include <string>

#include "little_endian.h"
#include "octex/versions.h"

namespace octex::container {

void encodeHeaderStart(const HeaderFormat& format, const ChannelLayout& layout, int maxDepth, const RootCube& root,
                       uint8_t* h) {
    std::memcpy(h + kOffMagic, format.magic, 8);
    le::put<uint16_t>(h + kOffVersionMajor, format.versionMajor);
    le::put<uint16_t>(h + kOffVersionMinor, format.versionMinor);
    le::put<uint32_t>(h + kOffHeaderSize, format.headerSize);
    h[kOffChannels] = layout.channels;
    h[kOffSampleType] = uint8_t(layout.type);
    h[kOffColorSpace] = uint8_t(layout.space);
    h[kOffRole] = uint8_t(layout.role);
    h[kOffChannelFlags] = layout.hasAlpha ? kChannelFlagAlpha : 0;
    h[kOffMaxDepth] = uint8_t(maxDepth);
    for (int a = 0; a < 3; ++a) le::put<double>(h + kOffRootOrigin + 8 * a, root.origin[a]);
    le::put<double>(h + kOffRootEdge, root.edge);
}

Status decodeHeaderStart(HeaderBytes& bytes, const HeaderFormat& format, HeaderStart& hd,
                         const std::function<Status(const uint8_t* header)>& formatFields) {
    // oct SPEC §3.1 (V1-V2), octr SPEC §9.1 (R1-R2): the magic.
    OCTEX_RETURN_IF_ERROR(bytes.need(8, "magic number"));
    if (std::memcmp(bytes.data(), format.magic, 8) != 0)
        return invalidData(std::memcmp(bytes.data(), format.otherMagic, 8) == 0 ? format.otherFormat : format.badMagic);
    // oct SPEC §3.2 (V3-V4), octr SPEC §9.1 (R3-R4): the version, decided from bytes 8-11 alone.
    OCTEX_RETURN_IF_ERROR(bytes.need(16, "header"));
    const uint8_t* d = bytes.data();
    hd.versionMajor = le::get<uint16_t>(d + kOffVersionMajor);
    hd.versionMinor = le::get<uint16_t>(d + kOffVersionMinor);
    hd.headerSize = le::get<uint32_t>(d + kOffHeaderSize);
    if (hd.versionMajor == 0) return invalidData("format version 0 does not exist");
    if (hd.versionMajor > format.versionMajor)
        return unsupported("format version " + formatVersion(hd.versionMajor, hd.versionMinor) +
                           " is not readable by this octex (reads 1.x up to " +
                           formatVersion(format.versionMajor, format.versionMinor) + ")");
    // oct SPEC §3.3 (V5), octr SPEC §9.1 (R5): the header size; the whole header, extension included, must be there.
    if (hd.headerSize < format.minHeaderSize || hd.headerSize > kMaxHeaderSize)
        return invalidData("header size " + std::to_string(hd.headerSize) + " is not " +
                           std::to_string(format.minHeaderSize) + ".." + std::to_string(kMaxHeaderSize));
    OCTEX_RETURN_IF_ERROR(bytes.need(hd.headerSize, "header"));
    d = bytes.data();
    // oct SPEC §3.4 (V6-V9), octr SPEC §9.1 (R6-R8): channel flags, layout, maximum depth.
    hd.layout.channels = d[kOffChannels];
    hd.layout.type = SampleType(d[kOffSampleType]);
    hd.layout.space = ColorSpace(d[kOffColorSpace]);
    hd.layout.role = Role(d[kOffRole]);
    if (d[kOffChannelFlags] & ~kChannelFlagAlpha) return invalidData("channel flags use undefined bits");
    hd.layout.hasAlpha = (d[kOffChannelFlags] & kChannelFlagAlpha) != 0;
    const Status layoutOk = hd.layout.validate();
    if (!layoutOk) return invalidData("header: " + layoutOk.message());
    hd.maxDepth = d[kOffMaxDepth];
    if (hd.maxDepth < 1 || hd.maxDepth > kMaxDepth)
        return invalidData("header: maximum depth " + std::to_string(hd.maxDepth) + " is not 1.." +
                           std::to_string(kMaxDepth));
    OCTEX_RETURN_IF_ERROR(formatFields(d));
    // oct SPEC §3.4 (V12), octr SPEC §9.1 (R11): the root cube.
    for (int a = 0; a < 3; ++a) hd.root.origin[a] = le::get<double>(d + kOffRootOrigin + 8 * a);
    hd.root.edge = le::get<double>(d + kOffRootEdge);
    if (!isValidRootCube(hd.root)) return invalidData("header: root cube is not finite with a positive edge");
    return Status::ok();
}

}  // namespace octex::container
