// A tool's texture input: '-' or a path, by the conventions of every input.
#include "octex_cli/texture_input.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

namespace octex::cli {

namespace {

/// A .oct made ready for minification in memory, kept with the access that walks it.
class MinifiableOctTexture final : public TextureAccess {
public:
    MinifiableOctTexture(OctFile file, double bleedTolerance)
        : m_file(std::move(file)), m_access(m_file.tree, bleedTolerance) {}
    const TextureInfo& info() const override { return m_access.info(); }
    std::unique_ptr<NodeSession> newSession() const override { return m_access.newSession(); }

private:
    OctFile m_file;
    OctreeAccess m_access;
};

/// The .octr magic number (formats/octr/SPEC.md; oct-info tells the files apart the same way).
bool isOctrMagic(const uint8_t* bytes, size_t size) {
    static const uint8_t kMagic[8] = {0x89, 'O', 'C', 'T', 'R', '\r', '\n', 0x1A};
    return size >= 8 && std::memcmp(bytes, kMagic, 8) == 0;
}

/// The metadata's "bleed_tolerance", or the default.
Result<double> bleedToleranceOf(const OctFile& file, const std::string& name) {
    const nlohmann::json metadata = nlohmann::json::parse(file.metadata, nullptr, false);
    if (!metadata.is_object() || !metadata.contains("bleed_tolerance")) return kDefaultBleedTolerance;
    const nlohmann::json& t = metadata["bleed_tolerance"];
    if (t.is_number() && t.get<double>() >= 0.0) return t.get<double>();
    if (t.is_string() && t.get<std::string>() == "inf") return std::numeric_limits<double>::infinity();
    return invalidData(name + ": metadata \"bleed_tolerance\" is " + t.dump() + ": expected a number >= 0 or \"inf\"");
}

/// A .oct from `in` made ready for minification.
Result<FilteredTexture> minifiableOct(InputStream& in, const TextureOpenOptions& options) {
    auto read = readOct(in, options.oct);
    if (!read) return read.status().code() == Errc::Io ? read.status() : read.status().withContext(in.name());
    OctFile file = std::move(read).value();
    FilteredTexture texture;
    OCTEX_ASSIGN_OR_RETURN(texture.bleedTolerance, bleedToleranceOf(file, in.name()));
    texture.flagsChanged = orNormalFlagsUp(file.tree);
    texture.mipValuesComputed = computeMipValues(file.tree);
    texture.access = std::make_unique<MinifiableOctTexture>(std::move(file), texture.bleedTolerance);
    return texture;
}

/// A stream (stdin, a pipe) told apart by its first 8 bytes.
Result<FilteredTexture> filteredFromStream(InputStream& in, const TextureOpenOptions& options) {
    uint8_t magic[8];
    OCTEX_ASSIGN_OR_RETURN(const size_t got, readUpTo(in, magic, sizeof magic));
    PrefixedInputStream stream(std::vector<uint8_t>(magic, magic + got), in);
    if (isOctrMagic(magic, got)) {
        FilteredTexture texture;
        texture.format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(texture.access, readTextureStream(stream, options));
        return texture;
    }
    return minifiableOct(stream, options);
}

}  // namespace

void FilteredTexture::report(Report& report) const {
    if (format != TextureFormat::Oct) return;
    report["flags_changed"] = flagsChanged;
    report["mip_values_computed"] = mipValuesComputed;
    if (std::isinf(bleedTolerance))
        report["bleed_tolerance"] = "inf";
    else
        report["bleed_tolerance"] = bleedTolerance;
}

Result<FilteredTexture> openFilteredTexture(Context& ctx, const std::string& path, const TextureOpenOptions& options) {
    if (path == "-") {
        OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<InputStream> in, ctx.openInput(path));
        return filteredFromStream(*in, options);
    }
    ctx.noteInput(path);
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<InputFile> file, InputFile::open(path));
    if (!file->isRegular()) return filteredFromStream(*file, options);
    uint8_t magic[8];
    const auto got = file->readAt(0, magic, sizeof magic);
    if (!got) return ioError(file->name() + ": read failed: " + got.status().message());
    if (isOctrMagic(magic, *got)) {
        FilteredTexture texture;
        texture.format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(texture.access, openTextureFile(std::move(file), options));
        return texture;
    }
    return minifiableOct(*file, options);  // the reader names what it is when it is neither
}

void TextureInputOptions::addMaxMemoryOption(CLI::App& app) {
    app.add_option("--max-memory-mb", maxMemoryMb,
                   "refuse a texture's tree, or a .octr read whole from a pipe or stdin, larger than this in memory")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 30))
        ->capture_default_str();
}

void TextureInputOptions::addCacheOption(CLI::App& app) {
    app.add_option("--cache-mb", cacheMb, "memory for the tiles of a .octr texture, in MiB")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 30))
        ->capture_default_str();
}

TextureOpenOptions TextureInputOptions::openOptions() const {
    TextureOpenOptions options;
    options.oct.limits.maxMemoryBytes = size_t(maxMemoryMb) << 20;
    options.octr.cacheBytes = size_t(cacheMb) << 20;
    options.octr.maxStreamBytes = maxMemoryMb << 20;
    return options;
}

Result<std::unique_ptr<TextureAccess>> openTexture(Context& ctx, const std::string& path,
                                                   const TextureOpenOptions& options) {
    if (path == "-") {
        OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<InputStream> in, ctx.openInput(path));
        return readTextureStream(*in, options);
    }
    ctx.noteInput(path);
    return openTextureFile(path, options);
}

Result<OctFile> readOctTexture(InputStream& in, const TextureInputOptions& options) {
    auto file = readOct(in, options.openOptions().oct);
    if (!file) return file.status().withContext(in.name());
    return file;
}

Result<std::unique_ptr<OctrFile>> openOctrTexture(Context& ctx, const std::string& path,
                                                  const TextureInputOptions& options) {
    const OctrReadOptions octr = options.openOptions().octr;
    if (path == "-") {
        OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<InputStream> in, ctx.openInput(path));
        return OctrFile::read(*in, octr);
    }
    ctx.noteInput(path);
    return OctrFile::open(path, octr);
}

}  // namespace octex::cli
