// octex-sample-asset: writes the generated sample asset (lib/sample_asset.h), a
// UV-mapped rounded box with a procedural checker-and-gradient map, as glTF 2.0:
// OUT.gltf, OUT.bin and OUT_baseColor.png. Same options, same bytes.
#include <string>

#include "octex/gltf_write.h"
#include "octex/sample_asset.h"
#include "octex_cli/command.h"
#include "octex_cli/exit_codes.h"
#include "octex_cli/json_report.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("octex-sample-asset", "Write the generated sample asset (a UV-mapped rounded box) as glTF");
    cmd.addJson();
    std::string output;
    octex::SampleAssetOptions options;
    CLI::App& app = cmd.app();
    app.add_option("-o,--output", output, "glTF file to write; NAME.bin and NAME_baseColor.png go beside it")
        ->required();
    app.add_option("--size", options.textureSize, "Width and height of the base colour map in texels")
        ->check(CLI::Range(64, 8192))
        ->capture_default_str();
    app.add_option("--tessellation", options.tessellation, "Segments per quarter circle of a rounded edge")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (output == "-")  // three files: no stdout
            return octex::cli::usageError("a glTF output needs a file path (its .bin and PNG are written beside it)");
        if (const octex::Status bad = octex::checkGltfOutputPath(output); !bad)
            return octex::cli::usageError(bad.message());  // the user's -o
        OCTEX_ASSIGN_OR_RETURN(const octex::SampleAsset asset, octex::makeSampleAsset(options));
        OCTEX_RETURN_IF_ERROR(octex::writeGltf(asset.mesh, asset.baseColor, output));
        ctx.info("wrote " + output + ": " + std::to_string(asset.mesh.vertexCount()) + " vertices, " +
                 std::to_string(asset.mesh.triangleCount()) + " triangles, " +
                 std::to_string(octex::kSampleAssetIslandCount) + " UV islands, " +
                 std::to_string(options.textureSize) + "x" + std::to_string(options.textureSize) + " map");
        if (ctx.json())
            octex::cli::printJsonReport(ctx, {{"output", output},
                                              {"vertices", asset.mesh.vertexCount()},
                                              {"triangles", asset.mesh.triangleCount()},
                                              {"islands", octex::kSampleAssetIslandCount},
                                              {"texture_size", options.textureSize},
                                              {"tessellation", options.tessellation}});
        return octex::Status::ok();
    });
}
