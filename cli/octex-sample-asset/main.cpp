// octex-sample-asset: writes the generated sample asset (lib/sample_asset.h), a
// UV-mapped rounded box with a procedural checker-and-gradient map, as glTF 2.0:
// OUT.gltf, OUT.bin and OUT_baseColor.png; or with --cage a subdivision cage
// (sample_cage.h) as OUT.obj, OUT.mtl and OUT_baseColor.png. Same options,
// same bytes.
#include <string>

#include "octex/gltf_write.h"
#include "octex/image_io.h"
#include "octex/obj_write.h"
#include "octex/sample_asset.h"
#include "octex/sample_cage.h"
#include "octex_cli/command.h"
#include "octex_cli/exit_codes.h"
#include "octex_cli/json_report.h"

namespace {

octex::Status writeCage(octex::cli::Context& ctx, const std::string& schemeName, const std::string& output,
                        int textureSize) {
    if (output.size() < 5 || output.compare(output.size() - 4, 4, ".obj") != 0)
        return octex::cli::usageError(output + ": a cage is written as OBJ: the output must end in .obj");
    const octex::SubdivisionScheme scheme = *octex::parseSubdivisionScheme(schemeName);
    OCTEX_ASSIGN_OR_RETURN(const octex::SampleCage sample, octex::makeSampleCage(scheme, textureSize));
    const std::string stem = output.substr(0, output.size() - 4);
    const size_t slash = stem.rfind('/');
    const std::string mapName = (slash == std::string::npos ? stem : stem.substr(slash + 1)) + "_baseColor.png";
    OCTEX_RETURN_IF_ERROR(octex::writeImage(sample.baseColor, stem + "_baseColor.png"));
    OCTEX_RETURN_IF_ERROR(octex::writeObjCage(sample.cage, output, mapName));
    ctx.info("wrote " + output + ": a " + schemeName + " cage of " + std::to_string(sample.cage.positions.size()) +
             " vertices and " + std::to_string(sample.cage.faceSizes.size()) + " faces, " +
             std::to_string(textureSize) + "x" + std::to_string(textureSize) + " map");
    if (ctx.json())
        octex::cli::printJsonReport(ctx, {{"output", output},
                                          {"cage", schemeName},
                                          {"vertices", sample.cage.positions.size()},
                                          {"faces", sample.cage.faceSizes.size()},
                                          {"creases", sample.cage.creases.size()},
                                          {"texture_size", textureSize}});
    return octex::Status::ok();
}

}  // namespace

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

    std::string cage;
    app.add_option("--cage", cage,
                   "write a subdivision cage for this scheme instead, as OBJ (-o NAME.obj; NAME.mtl and "
                   "NAME_baseColor.png beside it): catmull-clark (a cut box: quads, pentagons, a triangle, creases) "
                   "or loop (an octahedron)")
        ->check(CLI::IsMember({"catmull-clark", "loop"}));

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (output == "-")  // three files: no stdout
            return octex::cli::usageError(cage.empty() ? "a glTF output needs a file path (its .bin and PNG are "
                                                         "written beside it)"
                                                       : "an OBJ output needs a file path (its .mtl and PNG are "
                                                         "written beside it)");
        if (!cage.empty()) return writeCage(ctx, cage, output, options.textureSize);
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
