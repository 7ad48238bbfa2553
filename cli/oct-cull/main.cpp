// oct-cull: an editing texture (.oct) without the cells no surface of a mesh
// meets (DESIGN.md §6; paper §4.1, "cull cells no surface meets"):
// cullToSurface (cull.h) with the model's triangles moved into the texture's
// space (its parts, applyParts). A cell is met by exactly the rule uv2oct
// fills cells by, so culling with the model a texture was made from removes
// nothing. Nodes left without a leaf go; the others keep their held values
// and normal flags, and their mip values where nothing below them changed
// (the rest are recomputed when the input had mip values, so the output is
// as ready to pack as the input). Appends a history entry ("oct-cull").
#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "octex/cull.h"
#include "octex/gltf_read.h"
#include "octex/oct_file.h"
#include "octex/scene_geometry.h"
#include "octex/scene_read.h"
#include "octex_cli/command.h"
#include "octex_cli/history.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/texture_input.h"
#include "octex_cli/texture_output.h"

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-cull",
                            "Remove the cells of an editing texture (.oct) that no surface of a mesh meets");
    cmd.setFormats({octex::TextureFormat::Oct});
    cmd.addThreads();
    cmd.addJson();
    std::string input, model, output;
    octex::cli::ModelFlags modelFlags;
    octex::cli::TextureInputOptions textureInput;
    octex::cli::TextureOutputOptions textureOutput;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture to read (.oct, '-' = stdin)")->required();
    app.add_option("--mesh", model, "glTF model (.gltf or .glb) whose surface the kept cells meet")->required();
    app.add_option("-o,--output", output, "texture to write (.oct, '-' = stdout)")->required();
    textureOutput.addCompressOption(app);
    textureInput.addMaxMemoryOption(app);
    modelFlags.add(app);
    app.footer(
        "A leaf is kept when a triangle of the model (at its rest pose, moved into the\n"
        "texture's space by the parts its metadata records) has part of its area in the\n"
        "leaf's cell, by the rule uv2oct fills cells by (half-open cells: touching along an\n"
        "edge or a point is not meeting). Culling with the model the texture was made from\n"
        "removes nothing; a model whose parts the texture does not have is refused (exit 1).\n"
        "Nodes left empty go; the others keep their held values and normal flags, and their\n"
        "mip values where no leaf below them went. When the input has mip values, the nodes\n"
        "that lost surface get theirs recomputed (as oct-mip), so the output is ready to pack.\n"
        "A .octr is refused: unpack it first (oct-pack --unpack).\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));
        octex::GltfLoadOptions loadOptions = modelFlags.loadOptions();
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);  // the model and its buffers
        if (scene.triangleCount() == 0) return octex::invalidData(model + ": the model has no triangles");
        // Opened once the model's files are known, before the work: an output
        // that would replace one of them is refused at once.
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readEditingTexture(ctx, *in, textureInput));
        OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(file.metadata, in->name(), scene, model));

        const std::vector<octex::RasterTriangle> triangles = octex::restTriangles(scene);
        octex::CullOptions options;
        options.limits = textureInput.openOptions().oct.limits;
        octex::cli::Progress progress = ctx.progress("culling", triangles.size());
        options.progress = [&](uint64_t done, uint64_t) { progress.update(done); };
        octex::CullReport culled;
        OCTEX_ASSIGN_OR_RETURN(const octex::Octree tree, octex::cullToSurface(file.tree, triangles, options, &culled));
        progress.finish();
        if (culled.skippedTriangles > 0)
            ctx.warn(model + ": skipped " + std::to_string(culled.skippedTriangles) +
                     " degenerate or non-finite triangles (they meet no cell)");
        if (culled.leavesBefore > 0 && culled.leavesAfter == 0)
            ctx.warn(model +
                     ": the model meets none of the texture's cells: the output is empty (a texture of "
                     "another model?)");

        octex::cli::Report metadata = octex::cli::Report::parse(file.metadata);
        const octex::cli::Report settings = {{"mesh", octex::cli::meshSettings(model, scene)}};
        OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, settings));
        OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                               octex::cli::writeOctTexture(*out, tree, metadata.dump(), textureOutput));

        const uint64_t removedLeaves = culled.leavesBefore - culled.leavesAfter;
        const uint64_t removedNodes = culled.nodesBefore - culled.nodesAfter;
        uint64_t removedBytes = 0;
        for (uint64_t b : culled.removedBytes) removedBytes += b;
        ctx.info("wrote " + out->name() + ": removed " + std::to_string(removedLeaves) + " of " +
                 std::to_string(culled.leavesBefore) + " leaves and " + std::to_string(removedNodes) + " nodes (" +
                 std::to_string(removedBytes) + " bytes in memory); " + std::to_string(culled.mipValuesRecomputed) +
                 " mip values recomputed; " + std::to_string(bytes) + " bytes");
        if (ctx.json()) {
            const octex::OctreeStats s = file.tree.stats();
            octex::cli::Report perDepth = octex::cli::Report::array();
            for (int d = 0; d <= std::max(s.deepestLeaf, 0); ++d)
                perDepth.push_back({{"depth", d},
                                    {"leaves", culled.removedLeaves[size_t(d)]},
                                    {"nodes", culled.removedNodes[size_t(d)]},
                                    {"bytes", culled.removedBytes[size_t(d)]}});
            const octex::cli::Report report = {
                {"input", in->name()},
                {"mesh", model},
                {"output", out->name()},
                {"format", "oct"},
                {"triangles", culled.triangles},
                {"skipped_triangles", culled.skippedTriangles},
                {"leaves_before", culled.leavesBefore},
                {"leaves_after", culled.leavesAfter},
                {"nodes_before", culled.nodesBefore},
                {"nodes_after", culled.nodesAfter},
                {"removed", {{"leaves", removedLeaves}, {"nodes", removedNodes}, {"bytes", removedBytes}}},
                {"removed_per_depth", perDepth},
                {"memory_bytes_before", culled.memoryBytesBefore},
                {"memory_bytes_after", culled.memoryBytesAfter},
                {"mip_values_recomputed", culled.mipValuesRecomputed},
                {"bytes_before", file.fileBytes},
                {"bytes", bytes},
                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
