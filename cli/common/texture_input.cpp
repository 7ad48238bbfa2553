// A tool's texture input: '-' or a path, by the conventions of every input.
#include "octex_cli/texture_input.h"

#include <utility>
#include <vector>

#include "octex/normal_texture.h"
#include "octex/stream.h"
#include "octex/texture_file.h"
#include "octex_cli/bleed_tolerance.h"
#include "octex_cli/exit_codes.h"

namespace octex::cli {

Status moveIntoTextureSpace(const TextureFile& texture, const std::string& textureName, GltfScene& scene,
                            const std::string& modelName) {
    return moveIntoTextureSpace(texture.metadata(), textureName, scene, modelName);
}

Status moveIntoTextureSpace(const std::string& metadataJson, const std::string& textureName, GltfScene& scene,
                            const std::string& modelName) {
    Result<TextureParts> parts = partsFromMetadata(metadataJson);
    if (!parts) return parts.status().withContext(textureName);
    const Status moved = applyParts(scene, *parts);
    return moved ? moved : moved.withContext(modelName + " (with " + textureName + ")");
}

Result<bool> isNormalTextureFile(const TextureFile& texture, const std::string& name) {
    Result<bool> normal = isNormalTexture(texture.metadata(), texture.info().layout);
    if (!normal) return normal.status().withContext(name);
    return normal;
}

void reportMinification(const TextureFile& texture, Report& report) {
    const OctMinification* m = texture.minification();
    if (!m) return;
    report["flags_changed"] = m->flagsChanged;
    report["mip_values_computed"] = m->mipValuesComputed;
    report["bleed_tolerance"] = bleedToleranceValue(m->bleedTolerance);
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

Result<std::unique_ptr<TextureFile>> openTexture(Context& ctx, const std::string& path,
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

Result<OctFile> readEditingTexture(const Context& ctx, InputStream& in, const TextureInputOptions& options) {
    std::vector<uint8_t> head(8);
    OCTEX_ASSIGN_OR_RETURN(const size_t got, readUpTo(in, head.data(), head.size()));
    head.resize(got);
    if (textureFormatOfMagic(head.data(), head.size()) == TextureFormat::Octr)
        return usageError(in.name() + ": " + ctx.toolName() +
                          " edits .oct files; unpack the .octr first (oct-pack --unpack)");
    PrefixedInputStream stream(std::move(head), in);
    return readOctTexture(stream, options);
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
