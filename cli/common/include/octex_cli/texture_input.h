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

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/status.h"
#include "octex/texture_file.h"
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
Result<std::unique_ptr<TextureAccess>> openTexture(Context& ctx, const std::string& path,
                                                   const TextureOpenOptions& options = {});

/// A texture opened for filtered look-ups (openFilteredTexture).
struct FilteredTexture {
    std::unique_ptr<TextureAccess> access;
    TextureFormat format = TextureFormat::Oct;
    /// A .oct's: nodes whose normal flags orNormalFlagsUp() changed, and mip
    /// values computeMipValues() added, in memory (0 for a .octr, whose mip
    /// values and validity are stored).
    uint64_t flagsChanged = 0, mipValuesComputed = 0;
    /// The bleed tolerance the validity rule applied to a .oct: its metadata's
    /// "bleed_tolerance" (a number >= 0, or "inf"), else kDefaultBleedTolerance.
    double bleedTolerance = kDefaultBleedTolerance;

    /// Adds, for a .oct, "flags_changed", "mip_values_computed" and
    /// "bleed_tolerance" (a number, or "inf") to a tool's report.
    void report(Report& report) const;
};

/// Opens the texture `path` names ("-" = stdin) for minification (lookup.h,
/// DESIGN.md §4): a .octr as openTexture() does (it carries its mip values);
/// a .oct read whole, then, in memory, orNormalFlagsUp() and computeMipValues()
/// as oct-mip does (a tree octex wrote keeps its flags, and its mip values
/// when it has them), looked up through OctreeAccess with the bleed tolerance
/// above. The errors of openTexture(); InvalidData naming the file for a
/// "bleed_tolerance" that is neither.
Result<FilteredTexture> openFilteredTexture(Context& ctx, const std::string& path,
                                            const TextureOpenOptions& options = {});

/// Reads a .oct whole from `in` (from Context::openInput: a path or "-"), for
/// a tool that edits its tree, under --max-memory-mb: the errors of readOct,
/// named by the stream. Open the outputs between openInput and this call, so
/// that a clash or a missing folder fails before the work (DESIGN.md §11).
Result<OctFile> readOctTexture(InputStream& in, const TextureInputOptions& options);

/// Opens the .octr `path` names ("-" = stdin, read whole under
/// --max-memory-mb): the errors of Context::openInput and OctrFile.
Result<std::unique_ptr<OctrFile>> openOctrTexture(Context& ctx, const std::string& path,
                                                  const TextureInputOptions& options);

}  // namespace octex::cli
