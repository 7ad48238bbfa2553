// oct-paint-merge: paint projected from a camera onto the (posed) model, or
// another texture, merged into an editing texture (.oct) (DESIGN.md §6; paper
// §4): projectPaint (paint_projection.h) turns the painted image into a paint
// octree at the rest position of the surface it was painted on, blendPaint
// (blend.h) merges it keeping the texture's detail and drops the cells it
// made that no surface of the model meets (cullToSurface, cull.h). With --layer the
// paint is another texture of the same layout and root cube. Appends a history
// entry ("oct-paint-merge").
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "octex/blend.h"
#include "octex/camera_file.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/normal_texture.h"
#include "octex/oct_file.h"
#include "octex/paint_projection.h"
#include "octex/scene_geometry.h"
#include "octex/scene_read.h"
#include "octex/stream.h"
#include "octex/texture_file.h"
#include "octex_cli/command.h"
#include "octex_cli/history.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_input.h"
#include "octex_cli/texture_output.h"

namespace {

/// The paint image, decoded as the texture's values are (sRGB colour to
/// linear for an sRGB texture, else as stored), with straight alpha.
octex::Result<octex::TextureMap> readPaint(const std::string& path, const octex::ChannelLayout& layout,
                                           const octex::Camera& camera, const std::string& cameraPath) {
    OCTEX_ASSIGN_OR_RETURN(octex::DecodedMap decoded,
                           octex::readTextureMap(path, layout.space == octex::ColorSpace::Srgb));
    if (decoded.channels != 2 && decoded.channels != 4)
        return octex::invalidData(path + ": the paint has no alpha channel (" + std::to_string(decoded.channels) +
                                  " channels): save it with alpha where the paint is (RGBA, or grey and alpha)");
    if (decoded.map.width != camera.width || decoded.map.height != camera.height)
        return octex::invalidData(path + ": the paint is " + std::to_string(decoded.map.width) + "x" +
                                  std::to_string(decoded.map.height) + " pixels, but " + cameraPath + " renders " +
                                  std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                  " (paint over the render that camera made)");
    return std::move(decoded.map);
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-paint-merge",
                            "Merge paint projected from a camera onto a model, or another texture, into a texture");
    cmd.setFormats({octex::TextureFormat::Oct});
    cmd.addThreads();
    cmd.addJson();
    std::string input, model, cameraPath, paintPath, layerPath, output, modeName = "over";
    double opacity = 1.0, frame = 0.0;
    int maxDepth = 0;
    octex::cli::ModelFlags modelFlags;
    bool refineVisible = false, noCull = false;
    octex::cli::TextureInputOptions textureInput;
    octex::cli::TextureOutputOptions textureOutput;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture to paint on (.oct, '-' = stdin)")->required();
    app.add_option("--mesh", model,
                   "glTF model (.gltf or .glb) the texture belongs to: where paint is projected, and what culling "
                   "keeps (needed with --paint)");
    CLI::Option* cameraOpt =
        app.add_option("--camera", cameraPath, "camera JSON the paint was painted from (oct-render --camera-out)");
    CLI::Option* paintOpt = app.add_option("--paint", paintPath,
                                           "painted image (PNG, EXR, ...; RGBA or grey and alpha: alpha is where "
                                           "the paint is), the size of the camera's image");
    CLI::Option* layerOpt =
        app.add_option("--layer", layerPath, "another texture (.oct) of the same layout and root cube, as the paint");
    app.add_option("-o,--output", output, "texture to write (.oct, '-' = stdout)")->required();
    app.add_option("--mode", modeName, "how paint combines with the texture")
        ->check(CLI::IsMember({"over", "multiply", "add", "replace", "erase"}))
        ->capture_default_str();
    app.add_option("--opacity", opacity, "multiplies the paint's alpha")
        ->check(octex::cli::finiteNumber(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--max-depth", maxDepth, "deepest depth the paint is stored at (default: the texture's max depth)")
        ->check(CLI::Range(1, octex::kMaxDepth));
    CLI::Option* frameOpt =
        app.add_option("--frame", frame, "the model posed at this time of its animations, in seconds, as painted")
            ->check(octex::cli::finiteNumber());
    app.add_flag("--refine-visible", refineVisible,
                 "raise the texture's resolution over all the surface the camera sees, painted or not (paper 4.1 as "
                 "written; by default only under paint)");
    app.add_flag("--no-cull", noCull,
                 "keep the cells the merge made that no surface of the model meets (refined cells off the surface "
                 "keep the old colour, and look-ups beside them mix it in: for inspecting the refinement)");
    textureOutput.addCompressOption(app);
    textureInput.addMaxMemoryOption(app);
    modelFlags.add(app);
    paintOpt->needs(cameraOpt);
    cameraOpt->needs(paintOpt);
    paintOpt->excludes(layerOpt);
    app.footer(
        "Paint: render the model (oct-render MODEL --texture T --camera-out CAM.json -o view.png), paint over\n"
        "view.png, save it with alpha (paint.png), then\n"
        "  oct-paint-merge T.oct --mesh MODEL --camera CAM.json --paint paint.png -o T2.oct\n"
        "Surface the camera sees (front faces, not hidden; no fade at grazing angles) takes the paint at\n"
        "its pixel, stored at its rest position: the paint's cells are the size of a pixel on the\n"
        "surface, at most --max-depth deep. The texture is refined (its old values kept as held values,\n"
        "so look-ups do not move) where the paint is finer, the paint where the texture is, and each\n"
        "cell is blended once in linear light (lib/include/octex/blend.h):\n"
        "  over      a.P + (1 - a).x        multiply  x.(1 - a + a.P)      add  x + a.P\n"
        "  replace   P where a > 0          erase     alpha (1 - a).A; without alpha, cells where a >= 1/2 go\n"
        "(a = paint alpha x --opacity). Paint where the texture has no cell makes one (over, add, replace;\n"
        "without an alpha channel only where a >= 1/2). Then the cells the merge made that no surface\n"
        "meets are culled (--no-cull keeps them; the input's own cells stay: oct-cull culls those) and mip\n"
        "values recomputed where the input had them.\n"
        "The paint image must be the camera's size and have alpha (exit 1 otherwise); a grey paint paints\n"
        "grey, a 16-bit or float one is read at its depth. A camera that sees none of the model is refused\n"
        "(exit 1: a camera of another model?); paint that lands on no visible surface leaves the texture\n"
        "as it was, with a warning (exit 0). Normal textures cannot be painted (exit 1).\n"
        "--layer OTHER.oct merges another texture instead (same layout and root cube, else exit 1);\n"
        "--mesh is then optional (given, it culls).\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        auto lap = start;  // the phases' wall seconds, for --json
        const auto phaseSeconds = [&lap] {
            const auto now = std::chrono::steady_clock::now();
            const double seconds = std::chrono::duration<double>(now - lap).count();
            lap = now;
            return seconds;
        };
        octex::cli::Report phases;
        if (paintPath.empty() && layerPath.empty())
            return octex::cli::usageError("give the paint (--camera CAM.json --paint PAINT.png) or --layer OTHER.oct");
        if (!paintPath.empty() && model.empty()) return octex::cli::usageError("--paint needs --mesh MODEL.gltf");
        if (frameOpt->count() && paintPath.empty())
            return octex::cli::usageError("--frame poses the painted model: it needs --paint");
        if (refineVisible && paintPath.empty()) return octex::cli::usageError("--refine-visible needs --paint");
        OCTEX_ASSIGN_OR_RETURN(const octex::BlendMode mode, octex::parseBlendMode(modeName));
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));

        octex::GltfScene scene;
        if (!model.empty()) {
            octex::GltfLoadOptions loadOptions = modelFlags.loadOptions();
            if (frameOpt->count()) loadOptions.poseSeconds = frame;
            OCTEX_ASSIGN_OR_RETURN(scene, octex::loadScene(model, loadOptions));
            for (const std::string& file : scene.files) ctx.noteInput(file);  // the model and its buffers
            if (frameOpt->count() && scene.poseClamped)
                ctx.warn(model + ": --frame " + std::to_string(frame) + " s is outside the animation (0.." +
                         std::to_string(scene.animationSeconds) + " s): clamped");
            if (scene.triangleCount() == 0) return octex::invalidData(model + ": the model has no triangles");
        }
        octex::Camera camera;
        if (!paintPath.empty()) {
            ctx.noteInput(cameraPath);
            ctx.noteInput(paintPath);
            OCTEX_ASSIGN_OR_RETURN(camera, octex::readCamera(cameraPath));
        }
        if (!layerPath.empty()) ctx.noteInput(layerPath);
        // Opened once every input is known, before the work: an output that
        // would replace one of them is refused at once.
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readEditingTexture(ctx, *in, textureInput));
        const octex::Octree& texture = file.tree;
        OCTEX_ASSIGN_OR_RETURN(const bool isNormal, octex::isNormalTexture(file.metadata, texture.layout()));
        if (isNormal) return octex::invalidData(in->name() + ": a normal texture: painting normals is not supported");
        if (!model.empty())
            OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(file.metadata, in->name(), scene, model));
        const octex::OctreeLimits limits = textureInput.openOptions().oct.limits;
        phases["read"] = phaseSeconds();  // the model, camera and texture

        octex::Octree paint(octex::paintLayout(), texture.root(), texture.maxDepth());
        octex::cli::Report paintReport;
        if (!paintPath.empty()) {
            OCTEX_ASSIGN_OR_RETURN(const octex::TextureMap image,
                                   readPaint(paintPath, texture.layout(), camera, cameraPath));
            auto built = octex::RenderScene::build(octex::renderMeshes(scene));
            if (!built) return built.status().withContext(model);
            const octex::RenderScene renderScene = std::move(built).value();
            octex::Status usable = renderScene.checkCamera(camera);
            if (!usable) return usable.withContext(cameraPath);
            octex::ProjectionOptions projection;
            projection.maxDepth = maxDepth > 0 ? maxDepth : texture.maxDepth();
            projection.keepUnpainted = refineVisible;
            projection.limits = limits;
            octex::cli::Progress progress = ctx.progress("projecting", renderScene.triangleCount());
            projection.progress = [&](uint64_t done, uint64_t) { progress.update(done); };
            octex::ProjectionReport projected;
            OCTEX_ASSIGN_OR_RETURN(paint, octex::projectPaint(renderScene, camera, image, texture.root(), projection,
                                                              &projected));
            progress.finish();
            if (projected.pixelsOnModel == 0)
                return octex::invalidData(cameraPath + ": the camera sees none of " + model +
                                          " (a camera of another model?)");
            if (projected.cells == 0)
                ctx.warn(paintPath + ": no paint lands on the surface the camera sees: the texture is unchanged");
            paintReport = {{"camera", cameraPath},
                           {"paint", paintPath},
                           {"max_depth", projection.maxDepth},
                           {"pixels_on_model", projected.pixelsOnModel},
                           {"pixels_painted", projected.pixelsPainted},
                           {"triangles", projected.triangles},
                           {"samples", projected.samples},
                           {"samples_seen", projected.samplesSeen},
                           {"exact_rays", projected.exactRays},
                           {"cells", projected.cells},
                           {"depths", {projected.shallowestDepth, projected.deepestDepth}}};
        } else {
            OCTEX_ASSIGN_OR_RETURN(auto layerIn, ctx.openInput(layerPath));
            OCTEX_ASSIGN_OR_RETURN(const octex::OctFile layer,
                                   octex::cli::readEditingTexture(ctx, *layerIn, textureInput));
            if (layer.tree.layout() != texture.layout())
                return octex::invalidData(layerIn->name() + ": its channel layout differs from " + in->name() +
                                          "'s: layers must have the same layout");
            if (layer.tree.root() != texture.root())
                return octex::invalidData(layerIn->name() + ": its root cube differs from " + in->name() +
                                          "'s: layers must share texture space");
            OCTEX_ASSIGN_OR_RETURN(paint, octex::textureAsPaint(layer.tree, limits));
            paintReport = {{"layer", layerIn->name()}, {"cells", layer.tree.leafCount()}};
        }
        phases["paint"] = phaseSeconds();  // the paint image read and projected, or the layer read

        octex::BlendOptions blend;
        blend.mode = mode;
        blend.opacity = opacity;
        blend.limits = limits;
        const bool cull = !model.empty() && !noCull;
        const std::vector<octex::RasterTriangle> surface =
            cull ? octex::restTriangles(scene) : std::vector<octex::RasterTriangle>();
        if (cull) blend.surface = &surface;
        octex::BlendReport blended;
        OCTEX_ASSIGN_OR_RETURN(octex::Octree tree, octex::blendPaint(texture, paint, blend, &blended));
        phases["blend"] = phaseSeconds();  // with the cull

        octex::cli::Report metadata = octex::cli::Report::parse(file.metadata);
        octex::cli::Report settings = {{"mode", modeName}, {"opacity", opacity}};
        if (!paintPath.empty()) {
            settings["paint"] = std::filesystem::path(paintPath).filename().string();
            settings["camera"] = std::filesystem::path(cameraPath).filename().string();
            settings["max_depth"] = paintReport["max_depth"];
            if (frameOpt->count()) settings["frame_seconds"] = frame;
            if (refineVisible) settings["refine_visible"] = true;
        } else {
            settings["layer"] = std::filesystem::path(layerPath).filename().string();
        }
        if (!model.empty()) settings["mesh"] = octex::cli::meshSettings(model, scene);
        if (noCull) settings["cull"] = false;
        OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, settings));
        OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                               octex::cli::writeOctTexture(*out, tree, metadata.dump(), textureOutput));
        phases["write"] = phaseSeconds();

        ctx.info("wrote " + out->name() + ": " + std::to_string(blended.blended) + " leaves blended, " +
                 std::to_string(blended.added) + " added, " + std::to_string(blended.textureRefined) + " refined; " +
                 std::to_string(tree.leafCount()) + " leaves; " + std::to_string(bytes) + " bytes");
        if (ctx.json()) {
            const octex::cli::Report report = {
                {"input", in->name()},
                {"output", out->name()},
                {"format", "oct"},
                {"mode", modeName},
                {"opacity", opacity},
                {"source", paintReport},
                {"blend",
                 {{"paint_leaves", blended.paintLeaves},
                  {"boundary_cells", blended.boundaryCells},
                  {"texture_refined", blended.textureRefined},
                  {"paint_refined", blended.paintRefined},
                  {"blended", blended.blended},
                  {"added", blended.added},
                  {"removed", blended.removed},
                  {"held_blended", blended.heldBlended},
                  {"mip_values_recomputed", blended.mipValuesRecomputed}}},
                {"culled_leaves", blended.culled},
                {"leaves_before", texture.leafCount()},
                {"leaves_after", tree.leafCount()},
                {"bytes", bytes},
                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
                {"phase_seconds", phases}};
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
