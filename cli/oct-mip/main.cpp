// oct-mip: gives every interior node of an editing texture (.oct) its mip value
// (computeMipValues: surface-weighted, linear light, values already present kept)
// and ORs the normal flags up the tree (orNormalFlagsUp), DESIGN.md §4. Every
// value it adds is derived from the input, no point look-up changes, and it
// appends no history entry (formats/oct/SPEC.md §4.4): its output packs into
// the same .octr as its input, and a second run gives the same bytes.
// --bleed-tolerance T records T in the metadata ("bleed_tolerance"), the
// tolerance a later oct-pack marks validity for minification with; also no
// history entry, since it changes no value.
#include <chrono>
#include <string>

#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/texture_file.h"
#include "octex_cli/bleed_tolerance.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/texture_input.h"
#include "octex_cli/texture_output.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-mip",
                            "Give every node of an editing texture (.oct) its mip value and OR the normal flags up "
                            "the tree");
    cmd.setFormats({octex::TextureFormat::Oct});
    cmd.addThreads();
    cmd.addJson();
    std::string input, output;
    octex::cli::TextureInputOptions textureInput;
    octex::cli::TextureOutputOptions textureOutput;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture to read (.oct, '-' = stdin)")->required();
    app.add_option("-o,--output", output, "texture to write (.oct, '-' = stdout)")->required();
    textureOutput.addCompressOption(app);
    textureInput.addMaxMemoryOption(app);
    double bleedTolerance = 0.0;
    CLI::Option* bleedOpt = octex::cli::addBleedToleranceOption(
        app, bleedTolerance,
        "record T as the metadata's \"bleed_tolerance\", which oct-pack marks validity for minification with "
        "(default: the metadata is left as it is)");
    app.footer(
        "Mip values: every interior node without one gets the average, in linear light, of\n"
        "the surface below it (a leaf at depth d weighs 4^(max_depth - d)); mip values\n"
        "already present are kept, and averaged as stored. Normal flags: every node gets the\n"
        "OR of its interior children's flags and, when it has leaf children, of its own (a\n"
        "leaf stores none: its parent's flags stand for its surface). Point look-ups do not\n"
        "change. The metadata is carried unchanged (no history entry), so oct-pack gives the\n"
        "same .octr for the output as for the input when the input's flags were already ORed\n"
        "up (as every octex tool writes them), and oct-mip of its own output gives the same\n"
        "bytes. --bleed-tolerance T sets the metadata's \"bleed_tolerance\" to T (a number, or\n"
        "\"inf\"), and changes nothing else: still no history entry, since no value changes.\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readOctTexture(*in, textureInput));
        octex::Octree& tree = file.tree;
        const size_t flagsChanged = octex::orNormalFlagsUp(tree);
        const size_t kept = tree.stats().mipValues;
        const size_t computed = octex::computeMipValues(tree);
        if (*bleedOpt) {
            OCTEX_ASSIGN_OR_RETURN(file.metadata,
                                   octex::cli::withBleedTolerance(file.metadata, bleedTolerance, in->name()));
        } else {
            OCTEX_ASSIGN_OR_RETURN(bleedTolerance, octex::bleedToleranceOf(file.metadata, in->name()));
        }
        const octex::Minifiability validity = octex::minifiableNodes(tree, bleedTolerance);
        OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                               octex::cli::writeOctTexture(*out, tree, file.metadata, textureOutput));

        const octex::OctreeStats s = tree.stats();
        ctx.info("wrote " + out->name() + ": " + std::to_string(computed) + " mip values computed, " +
                 std::to_string(kept) + " kept; normal flags changed on " + std::to_string(flagsChanged) + " nodes; " +
                 std::to_string(validity.invalid) + " not valid for minification; " + std::to_string(bytes) + " bytes");
        if (ctx.json()) {
            const octex::cli::Report report = {
                {"input", in->name()},
                {"output", out->name()},
                {"format", "oct"},
                {"nodes", s.nodes},
                {"leaves", s.leaves},
                {"mip_values", s.mipValues},
                {"mip_values_computed", computed},
                {"mip_values_kept", kept},
                {"normal_flags_changed", flagsChanged},
                {"bleed_tolerance", octex::cli::bleedToleranceValue(bleedTolerance)},
                {"invalid_nodes", validity.invalid},
                {"bytes", bytes},
                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
