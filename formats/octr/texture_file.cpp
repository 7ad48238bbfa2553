// openTextureFile, readTextureStream: a .oct or .octr by its magic, as a TextureFile.
#include "octex/texture_file.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

#include "../io/header_start.h"

namespace octex {

Result<double> bleedToleranceOf(const std::string& metadataJson, const std::string& name) {
    const nlohmann::json metadata = nlohmann::json::parse(metadataJson, nullptr, false);
    if (!metadata.is_object()) return invalidData(name + ": metadata is not a JSON object");
    const auto t = metadata.find("bleed_tolerance");
    if (t == metadata.end()) return kDefaultBleedTolerance;
    if (t->is_number() && t->get<double>() >= 0.0) return t->get<double>();
    if (t->is_string() && t->get<std::string>() == "inf") return std::numeric_limits<double>::infinity();
    return invalidData(name + ": metadata \"bleed_tolerance\" is " + t->dump() + ", not a number >= 0 or \"inf\"");
}

namespace {

/// A .oct texture read whole, kept with the access that walks it.
class OctTexture final : public TextureFile {
public:
    OctTexture(OctFile file, const OctMinification* minification)
        : m_file(std::move(file)),
          m_minification(minification ? *minification : OctMinification{}),
          m_minified(minification != nullptr),
          m_access(m_file.tree, m_minification.bleedTolerance) {}
    const TextureInfo& info() const override { return m_access.info(); }
    std::unique_ptr<NodeSession> newSession() const override { return m_access.newSession(); }
    TextureFormat format() const override { return TextureFormat::Oct; }
    const std::string& metadata() const override { return m_file.metadata; }
    const OctMinification* minification() const override { return m_minified ? &m_minification : nullptr; }

private:
    OctFile m_file;
    OctMinification m_minification;
    bool m_minified;
    OctreeAccess m_access;  // after m_file, whose tree it walks
};

/// A .oct read from `in` (from its start), its errors named by the file (a read error already names it).
Result<std::unique_ptr<TextureFile>> readOctTexture(InputStream& in, const std::string& name,
                                                    const TextureOpenOptions& options) {
    auto read = readOct(in, options.oct);
    if (!read) return read.status().code() == Errc::Io ? read.status() : read.status().withContext(name);
    OctFile file = std::move(read).value();
    if (!options.minify) return std::unique_ptr<TextureFile>(new OctTexture(std::move(file), nullptr));
    OctMinification m;
    OCTEX_ASSIGN_OR_RETURN(m.bleedTolerance, bleedToleranceOf(file.metadata, name));
    m.flagsChanged = orNormalFlagsUp(file.tree);
    m.mipValuesComputed = computeMipValues(file.tree);
    return std::unique_ptr<TextureFile>(new OctTexture(std::move(file), &m));
}

}  // namespace

std::optional<TextureFormat> textureFormatOfMagic(const uint8_t* bytes, size_t size) {
    if (size < 8) return std::nullopt;
    if (std::memcmp(bytes, container::kOctrMagic, 8) == 0) return TextureFormat::Octr;
    if (std::memcmp(bytes, container::kOctMagic, 8) == 0) return TextureFormat::Oct;
    return std::nullopt;
}

Result<std::unique_ptr<TextureFile>> readTextureStream(InputStream& in, const TextureOpenOptions& options) {
    // Its magic number first, refused at once when it is neither format.
    uint8_t magic[8];
    OCTEX_ASSIGN_OR_RETURN(const size_t got, readUpTo(in, magic, sizeof magic));
    PrefixedInputStream stream(std::vector<uint8_t>(magic, magic + got), in);
    const std::optional<TextureFormat> format = textureFormatOfMagic(magic, got);
    if (format == TextureFormat::Octr) {
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::read(stream, options.octr));
        return std::unique_ptr<TextureFile>(std::move(f));
    }
    if (format != TextureFormat::Oct)
        return invalidData(in.name() + ": neither an .oct nor an .octr file (bad magic number)");
    return readOctTexture(stream, in.name(), options);
}

Result<std::unique_ptr<TextureFile>> openTextureFile(std::unique_ptr<InputFile> file,
                                                     const TextureOpenOptions& options) {
    if (!file->isRegular()) return readTextureStream(*file, options);  // a pipe or a device
    uint8_t magic[8];
    const auto got = file->readAt(0, magic, sizeof magic);
    if (!got) return ioError(file->name() + ": read failed: " + got.status().message());
    if (textureFormatOfMagic(magic, *got) == TextureFormat::Octr) {
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::open(std::move(file), options.octr));
        return std::unique_ptr<TextureFile>(std::move(f));
    }
    // Anything else is read as a .oct, whose reader names what it is instead.
    return readOctTexture(*file, file->name(), options);
}

Result<std::unique_ptr<TextureFile>> openTextureFile(const std::string& path, const TextureOpenOptions& options) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<InputFile> file, InputFile::open(path));
    return openTextureFile(std::move(file), options);
}

}  // namespace octex
