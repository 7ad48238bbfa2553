// oct-procedural: writes a procedural octree texture (lib/procedural.h) as .oct,
// for demos, tests and benchmarks. Same options, same bytes.
#include <string>

#include "octex/oct_file.h"
#include "octex/procedural.h"
#include "octex_cli/command.h"
#include "octex_cli/history.h"
#include "octex_cli/json_report.h"
#include "octex_cli/texture_output.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-procedural", "Write a procedural octree texture (a coloured sphere shell) as .oct");
    cmd.setFormats({octex::TextureFormat::Oct});
    cmd.addThreads();
    cmd.addJson();
    std::string output, shape = "sphere";
    int depth = 8;
    octex::cli::TextureOutputOptions textureOutput;
    CLI::App& app = cmd.app();
    app.add_option("-o,--output", output, "texture to write ('-' = stdout)")->required();
    app.add_option("--shape", shape, "surface whose cells are coloured")
        ->check(CLI::IsMember({"sphere"}))
        ->capture_default_str();
    app.add_option("--depth", depth, "depth of every leaf")
        ->check(CLI::Range(1, octex::kMaxDepth))
        ->capture_default_str();
    textureOutput.addCompressOption(app);

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        OCTEX_ASSIGN_OR_RETURN(const octex::Octree tree, octex::makeSphereShellTexture(depth));
        octex::cli::Report metadata = {{"source", {{"procedural", shape}}}};
        OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, {{"shape", shape}, {"depth", depth}}));
        OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                               octex::cli::writeOctTexture(*out, tree, metadata.dump(), textureOutput));
        if (ctx.json())
            octex::cli::printJsonReport(ctx, {{"output", output},
                                              {"depth", depth},
                                              {"nodes", tree.nodeCount()},
                                              {"leaves", tree.leafCount()},
                                              {"bytes", bytes}});
        return octex::Status::ok();
    });
}
