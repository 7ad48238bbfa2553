// oct-procedural: writes a procedural octree texture (lib/procedural.h) as .oct,
// for demos, tests and benchmarks. Same options, same bytes.
#include <string>

#include "octex/oct_file.h"
#include "octex/procedural.h"
#include "octex/version.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-procedural", "Write a procedural octree texture (a coloured sphere shell) as .oct");
    cmd.setFormatVersions("oct " + std::to_string(octex::kOctVersionMajor) + "." +
                          std::to_string(octex::kOctVersionMinor));
    cmd.addThreads();
    cmd.addJson();
    std::string output, shape = "sphere";
    int depth = 8;
    bool compress = false;
    CLI::App& app = cmd.app();
    app.add_option("-o,--output", output, "texture to write ('-' = stdout)")->required();
    app.add_option("--shape", shape, "surface whose cells are coloured")
        ->check(CLI::IsMember({"sphere"}))
        ->capture_default_str();
    app.add_option("--depth", depth, "depth of every leaf")
        ->check(CLI::Range(1, octex::kMaxDepth))
        ->capture_default_str();
    app.add_flag("--compress", compress, "store the node records as a zstd frame");

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        OCTEX_ASSIGN_OR_RETURN(const octex::Octree tree, octex::makeSphereShellTexture(depth));
        const octex::cli::Report metadata = {
            {"source", {{"procedural", shape}}},
            {"history", {{{"tool", "oct-procedural"},
                          {"version", OCTEX_VERSION_STRING},
                          {"settings", {{"shape", shape}, {"depth", depth}}}}}}};
        octex::OctWriteOptions options;
        if (compress) options.encoding = octex::OctBodyEncoding::Zstd;
        OCTEX_RETURN_IF_ERROR(octex::writeOct(*out, tree, metadata.dump(), options));
        const uint64_t bytes = out->bytesWritten();
        OCTEX_RETURN_IF_ERROR(out->commit());
        if (ctx.json())
            octex::cli::printJsonReport(ctx, {{"output", output}, {"depth", depth}, {"nodes", tree.nodeCount()},
                                              {"leaves", tree.leafCount()}, {"bytes", bytes}});
        return octex::Status::ok();
    });
}
