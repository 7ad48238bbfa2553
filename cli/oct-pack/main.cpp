// oct-pack: the editing file (.oct) to the tiled render file (.octr), computing
// the mip values the input lacks and marking the nodes valid for minification
// (minifiableNodes, with --bleed-tolerance or the metadata's), and back with
// --unpack. Lossless both ways; the metadata is carried unchanged.
#include <chrono>
#include <string>
#include <vector>

#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/texture_file.h"
#include "octex_cli/bleed_tolerance.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/texture_input.h"
#include "octex_cli/texture_output.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-pack", "Convert an editing texture (.oct) to a tiled render texture (.octr), or back");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addThreads();
    cmd.addJson();
    std::string input, output;
    int tileDepth = 0;
    bool unpack = false;
    octex::cli::TextureInputOptions textureInput;
    octex::cli::TextureOutputOptions textureOutput;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture to read: .oct, or .octr with --unpack ('-' = stdin)")->required();
    app.add_option("-o,--output", output, "texture to write: .octr, or .oct with --unpack ('-' = stdout)")->required();
    CLI::Option* unpackOpt = app.add_flag("--unpack", unpack, "read a .octr and write the .oct it holds");
    app.add_option("--tile-depth", tileDepth,
                   "depth whose nodes root the tiles, 1..the texture's maximum depth (default: automatic, "
                   "about 16384 leaves per tile)")
        ->check(CLI::Range(1, octex::kMaxDepth))
        ->excludes(unpackOpt);
    double bleedTolerance = 0.0;
    CLI::Option* bleedOpt =
        octex::cli::addBleedToleranceOption(app, bleedTolerance,
                                            "mark a node whose normals oppose valid for minification only when every "
                                            "leaf below is within T of its mip value; 'inf': every node valid "
                                            "(default: the metadata's \"bleed_tolerance\", else 1/255)")
            ->excludes(unpackOpt);
    textureOutput.addCompressOption(app, "store each tile (or, with --unpack, the .oct body) as a zstd frame");
    textureInput.addMaxMemoryOption(app);

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        octex::cli::Report report;

        if (unpack) {
            OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<octex::OctrFile> file,
                                   octex::cli::openOctrTexture(ctx, input, textureInput));
            OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
            OCTEX_ASSIGN_OR_RETURN(const octex::Octree tree, file->toOctree(textureInput.openOptions().oct.limits));
            OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                                   octex::cli::writeOctTexture(*out, tree, file->metadata(), textureOutput));
            report = {{"input", file->name()},
                      {"output", out->name()},
                      {"format", "oct"},
                      {"nodes", tree.nodeCount()},
                      {"leaves", tree.leafCount()},
                      {"tiles", file->header().tileCount},
                      {"bytes", bytes}};
        } else {
            OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));
            OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
            OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readOctTexture(*in, textureInput));
            octex::Octree& tree = file.tree;
            if (tileDepth > tree.maxDepth())
                return octex::cli::usageError("--tile-depth " + std::to_string(tileDepth) + " is over " + in->name() +
                                              "'s maximum depth " + std::to_string(tree.maxDepth()));
            const size_t computed = octex::computeMipValues(tree);
            if (!*bleedOpt) {
                OCTEX_ASSIGN_OR_RETURN(bleedTolerance, octex::bleedToleranceOf(file.metadata, in->name()));
            }
            const octex::Minifiability validity = octex::minifiableNodes(tree, bleedTolerance);
            octex::OctrWriteOptions options;
            options.validity = &validity;
            options.tileDepth = tileDepth > 0 ? tileDepth : octex::chooseOctrTileDepth(tree);
            options.compress = textureOutput.compress;
            OCTEX_RETURN_IF_ERROR(octex::writeOctr(*out, tree, file.metadata, options).withContext(out->name()));
            const uint64_t bytes = out->bytesWritten();
            OCTEX_RETURN_IF_ERROR(out->commit());
            const octex::OctreeStats s = tree.stats();
            report = {{"input", in->name()},
                      {"output", out->name()},
                      {"format", "octr"},
                      {"tile_depth", options.tileDepth},
                      {"tile_depth_from", tileDepth > 0 ? "--tile-depth" : "auto"},
                      {"tiles", 1 + s.nodesPerDepth[size_t(options.tileDepth)]},
                      {"mip_values_computed", computed},
                      {"bleed_tolerance", octex::cli::bleedToleranceValue(bleedTolerance)},
                      {"invalid_nodes", validity.invalid},
                      {"nodes", s.nodes},
                      {"leaves", s.leaves},
                      {"bytes", bytes},
                      {"bytes_per_leaf", s.leaves ? double(bytes) / double(s.leaves) : 0.0}};
        }
        report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ctx.info("wrote " + report["output"].get<std::string>() + ": " +
                 std::to_string(report["bytes"].get<uint64_t>()) + " bytes");
        if (ctx.json()) octex::cli::printJsonReport(ctx, report);
        return octex::Status::ok();
    });
}
