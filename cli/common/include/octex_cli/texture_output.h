// The texture output of a texture-out tool (DESIGN.md §10.1): the .oct it
// writes to an output from Context::openOutput, with --compress.
//
//     octex::cli::TextureOutputOptions output;
//     output.addCompressOption(cmd.app());
//     ...
//     OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(path, true));
//     OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes, octex::cli::writeOctTexture(*out, tree, metadata, output));
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "octex/oct_file.h"
#include "octex/octree.h"
#include "octex/status.h"
#include "octex_cli/atomic_output.h"

namespace octex::cli {

/// How a texture is written.
struct TextureOutputOptions {
    bool compress = false;  ///< --compress: the body as one zstd frame

    /// Declares `--compress`, described by `help`.
    void addCompressOption(CLI::App& app, const std::string& help = "store the node records as a zstd frame");

    /// The options as writeOct takes them.
    OctWriteOptions octOptions() const;
};

/// Writes `tree` with `metadata` (a JSON object, see history.h) to `out` as
/// .oct and commits it; returns the bytes written. The errors of writeOct,
/// named by the output, and of AtomicOutput::commit.
Result<uint64_t> writeOctTexture(AtomicOutput& out, const Octree& tree, const std::string& metadata,
                                 const TextureOutputOptions& options);

}  // namespace octex::cli
