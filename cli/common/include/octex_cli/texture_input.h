// The texture input of a texture-in tool (DESIGN.md §10.1): a .oct or .octr
// named by a path, or '-' for stdin, opened by the conventions of DESIGN.md
// §11 (stdin refused at a terminal and taken once; the file recorded as an
// input, so no output replaces it), and the options that bound it.
//
//     octex::cli::TextureInputOptions input;
//     input.addMaxMemoryOption(cmd.app());
//     ...
//     OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(path));
//     OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
//     OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readOctTexture(*in, input));
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/status.h"
#include "octex/texture_file.h"
#include "octex/texture_parts.h"
#include "octex_cli/context.h"
#include "octex_cli/json_report.h"

namespace octex::cli {

/// What bounds a texture read: the memory a tree (or a .octr read whole from
/// a stream) may take, and the tile cache of a .octr looked up by tiles.
struct TextureInputOptions {
    uint64_t maxMemoryMb = 16384;  ///< --max-memory-mb
    uint64_t cacheMb = 256;        ///< --cache-mb

    /// Declares `--max-memory-mb N` (1..2^30 MiB, default 16384).
    void addMaxMemoryOption(CLI::App& app);
    /// Declares `--cache-mb N` (1..2^30 MiB, default 256), for tools that look a texture up.
    void addCacheOption(CLI::App& app);

    /// The limits as the formats library takes them.
    TextureOpenOptions openOptions() const;
};

/// Opens the texture `path` names for look-ups, .oct or .octr by its magic
/// (openTextureFile); "-" reads it from stdin (readTextureStream). The errors
/// of Context::openInput (a terminal on stdin, stdin twice) and of those.
Result<std::unique_ptr<TextureFile>> openTexture(Context& ctx, const std::string& path,
                                                 const TextureOpenOptions& options = {});

/// Moves a model loaded from `modelName` into the space of the texture
/// opened from `textureName`: applyParts() with the parts its metadata
/// records (texture_parts.h; none: the rest pose). InvalidData naming the
/// texture for malformed parts, naming the model for a part the texture lacks.
Status moveIntoTextureSpace(const TextureFile& texture, const std::string& textureName, GltfScene& scene,
                            const std::string& modelName);
/// The same for a texture whose metadata JSON is `metadataJson` (a .oct read
/// whole, readOctTexture()).
Status moveIntoTextureSpace(const std::string& metadataJson, const std::string& textureName, GltfScene& scene,
                            const std::string& modelName);

/// Whether the texture opened from `name` is a normal texture (its metadata's
/// "normal" member, normal_texture.h): the errors of isNormalTexture() (a
/// malformed member, a newer version, a layout no normal texture has) named
/// by `name`.
Result<bool> isNormalTextureFile(const TextureFile& texture, const std::string& name);

/// Adds, for a .oct opened with TextureOpenOptions::minify, what was done to
/// it in memory to a tool's report: "flags_changed", "mip_values_computed" and
/// "bleed_tolerance" (a number, or "inf").
void reportMinification(const TextureFile& texture, Report& report);

/// Reads a .oct whole from `in` (from Context::openInput: a path or "-"), for
/// a tool that edits its tree, under --max-memory-mb: the errors of readOct,
/// named by the stream. Open the outputs between openInput and this call, so
/// that a clash or a missing folder fails before the work (DESIGN.md §11).
Result<OctFile> readOctTexture(InputStream& in, const TextureInputOptions& options);

/// readOctTexture for a tool that edits the tree: a .octr (by its magic) is
/// refused first, Usage "NAME: TOOL edits .oct files; unpack the .octr first
/// (oct-pack --unpack)".
Result<OctFile> readEditingTexture(const Context& ctx, InputStream& in, const TextureInputOptions& options);

/// Opens the .octr `path` names ("-" = stdin, read whole under
/// --max-memory-mb): the errors of Context::openInput and OctrFile.
Result<std::unique_ptr<OctrFile>> openOctrTexture(Context& ctx, const std::string& path,
                                                  const TextureInputOptions& options);

}  // namespace octex::cli
