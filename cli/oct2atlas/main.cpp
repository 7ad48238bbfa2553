// oct2atlas: an octree texture baked into a UV atlas of the model's own and a
// glTF any viewer loads (DESIGN.md §8, paper §6.3): makeAtlas (atlas.h) over
// the model's triangles in the texture's space, bakeAtlas (atlas_bake.h), the
// maps encoded (image_io.h) and the model written again with the atlas
// (gltf_atlas.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "octex/atlas.h"
#include "octex/atlas_bake.h"
#include "octex/gltf_atlas.h"
#include "octex/gltf_bake.h"
#include "octex/gltf_read.h"
#include "octex/image_io.h"
#include "octex/scene_atlas.h"
#include "octex/scene_read.h"
#include "octex/texture_file.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/texture_input.h"

namespace {

namespace fs = std::filesystem;

/// The glTF map a texture replaces: its layout's role, or its metadata's normal member.
octex::Result<octex::GltfMapRole> mapRoleOf(const octex::TextureFile& texture, const std::string& name) {
    OCTEX_ASSIGN_OR_RETURN(const bool normal, octex::cli::isNormalTextureFile(texture, name));
    if (normal) return octex::GltfMapRole::Normal;
    switch (texture.info().layout.role) {
        case octex::Role::BaseColor: return octex::GltfMapRole::BaseColor;
        case octex::Role::Emissive: return octex::GltfMapRole::Emissive;
        case octex::Role::MetallicRoughness: return octex::GltfMapRole::MetallicRoughness;
        case octex::Role::Occlusion: return octex::GltfMapRole::Occlusion;
        case octex::Role::Other: break;
    }
    return octex::invalidData(name + ": the texture's role is no glTF material map (its layout says \"other\")");
}

/// The first of `inputs` that writing `output` would replace (gltf_atlas.h's
/// files: OUT.gltf or OUT.glb, OUT.bin, OUT_atlasN.*), or "".
std::string inputReplaced(const std::vector<std::string>& inputs, const std::string& output) {
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(output, ec);
    const std::string stem = out.stem().string();
    for (const std::string& input : inputs) {
        const fs::path in = fs::weakly_canonical(input, ec);
        if (ec || in.parent_path() != out.parent_path()) continue;
        const std::string name = in.filename().string();
        if (name == out.filename().string() || name == stem + ".bin" || name.rfind(stem + "_atlas", 0) == 0)
            return input;
    }
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct2atlas", "Bake an octree texture into a UV atlas and write the model as glTF with it");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addThreads();
    cmd.addJson();
    std::string input, model, output, format = "png";
    uint32_t size = 0, padding = 2;
    double texelsPerUnit = 0.0, maxStretch = octex::ParamOptions{}.maxStretch;
    octex::cli::ModelFlags modelFlags;
    octex::cli::TextureInputOptions textureInput;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture to bake (.oct or .octr, '-' = stdin)")->required();
    app.add_option("--mesh", model, "glTF model (.gltf or .glb) the atlas is made for")->required();
    app.add_option("-o,--output", output, "glTF to write: OUT.gltf (maps and .bin beside it) or OUT.glb")->required();
    auto* sizeOpt = app.add_option("--size", size, "the maps' edge in texels; alone: the density that fills one map")
                        ->check(CLI::Range(1u, 65536u));
    app.add_option("--texels-per-unit", texelsPerUnit,
                   "texels per unit of surface length (default: one per finest cell of the texture)")
        ->check(CLI::PositiveNumber)
        ->excludes(sizeOpt);
    app.add_option("--padding", padding, "gutter texels around every chart (default 2)")->check(CLI::Range(0u, 4096u));
    app.add_option("--format", format, "map file format (default png)")->check(CLI::IsMember({"png", "exr"}));
    app.add_option("--max-stretch", maxStretch, "charts whose L2 stretch is above this are split (default 1.5)")
        ->check(CLI::Range(1.0, 1e6));
    textureInput.addMaxMemoryOption(app);
    textureInput.addCacheOption(app);
    modelFlags.add(app);
    app.footer(
        "The model's triangles (rest pose, moved into the texture's space by the parts its\n"
        "metadata records) are cut into charts, each laid flat (planar or least-squares\n"
        "conformal, split until no triangle flips and the stretch is within --max-stretch),\n"
        "packed with --padding gutters into square maps and baked: every texel reads the\n"
        "texture's filtered look-up at the surface point it shows, gutter texels the surface\n"
        "just across the chart's edge. The glTF written is the model with a new TEXCOORD set\n"
        "and the map of the texture's role (baseColor, emissive, metallicRoughness, occlusion)\n"
        "pointing at the atlas; everything else is kept. Surface the texture has no colour\n"
        "for (another mesh of the object) is reported as a share of the area.\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        auto lapStart = start;
        auto lap = [&] {  // seconds since the last lap
            const auto now = std::chrono::steady_clock::now();
            const double seconds = std::chrono::duration<double>(now - lapStart).count();
            lapStart = now;
            return seconds;
        };
        if (sizeOpt->count() && 2 * uint64_t(padding) >= size)
            return octex::cli::usageError("--padding " + std::to_string(padding) + " leaves no room in maps of " +
                                          std::to_string(size) + " texels");
        const std::string ext = fs::path(output).extension().string();
        std::string lowerExt = ext;
        for (char& c : lowerExt) c = char(std::tolower(static_cast<unsigned char>(c)));
        if (lowerExt != ".gltf" && lowerExt != ".glb")
            return octex::cli::usageError(output + ": the output must end in .gltf or .glb");
        if (format == "exr" && lowerExt == ".glb")
            return octex::cli::usageError(output + ": a .glb carries PNG maps only (--format exr needs .gltf)");

        octex::GltfLoadOptions loadOptions = modelFlags.loadOptions();
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);
        if (scene.triangleCount() == 0) return octex::invalidData(model + ": the model has no triangles");
        if (const std::string clash = inputReplaced(scene.files, output); !clash.empty())
            return octex::cli::usageError(output + ": would replace " + clash + ", which this run reads");

        octex::TextureOpenOptions open = textureInput.openOptions();
        open.minify = true;  // the filtered look-up reads mip values
        OCTEX_ASSIGN_OR_RETURN(auto texture, octex::cli::openTexture(ctx, input, open));
        const std::string textureName = input == "-" ? "<stdin>" : input;
        OCTEX_ASSIGN_OR_RETURN(const octex::GltfMapRole role, mapRoleOf(*texture, textureName));
        if (role == octex::GltfMapRole::Normal)
            return octex::unsupported(textureName +
                                      ": a normal texture cannot be baked into an atlas yet (its rest-space normals "
                                      "need the atlas's tangent frames)");
        OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*texture, textureName, scene, model));

        const octex::TextureInfo& info = texture->info();
        octex::AtlasOptions options;
        options.param.maxStretch = maxStretch;
        options.pack.padding = padding;
        options.pack.size = size;
        options.pack.texelsPerUnit = texelsPerUnit > 0.0 ? texelsPerUnit
                                     : sizeOpt->count()  ? 0.0
                                                         : 1.0 / info.root.cellEdge(info.maxDepth);
        const double readSeconds = lap();  // the model and the texture (its mip values in memory)
        OCTEX_ASSIGN_OR_RETURN(const octex::SceneMesh mesh, octex::sceneMesh(scene));
        OCTEX_ASSIGN_OR_RETURN(const octex::Atlas atlas, octex::makeAtlas(mesh.positions, mesh.triangles, options));
        const octex::Packing& packing = atlas.packing;
        lap();  // makeAtlas times its own phases

        uint64_t boxTexels = 0;  // what bakeAtlas reports its progress in
        for (const octex::PackedChart& c : packing.charts)
            boxTexels += uint64_t(c.box[2] - c.box[0]) * (c.box[3] - c.box[1]);
        octex::cli::Progress progress = ctx.progress("baking", boxTexels);
        octex::AtlasBakeOptions bakeOptions;
        bakeOptions.progress = [&](uint64_t done, uint64_t) { progress.update(done); };
        OCTEX_ASSIGN_OR_RETURN(const octex::AtlasBake bake,
                               octex::bakeAtlas(*texture, atlas.segmentation, atlas.param, packing, bakeOptions));
        progress.finish();
        const double bakeSeconds = lap();
        const double uncolouredShare = bake.surfaceArea > 0.0 ? bake.uncolouredArea / bake.surfaceArea : 0.0;
        if (bake.uncolouredTexels > 0)
            ctx.warn(model + ": " + std::to_string(uncolouredShare * 100.0).substr(0, 5) +
                     "% of the surface finds no colour in " + textureName + " (black in the atlas)");

        const int srgbChannels = info.layout.space == octex::ColorSpace::Srgb
                                     ? int(info.layout.channels) - (info.layout.hasAlpha ? 1 : 0)
                                     : 0;
        const bool sixteenBit = info.layout.type != octex::SampleType::U8;
        std::vector<octex::AtlasMapFile> maps;
        for (uint32_t m = 0; m < packing.mapCount; ++m) {
            const std::string name = "atlas" + std::to_string(m) + "." + format;
            OCTEX_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes,
                                   octex::encodeMapImage(name, int(bake.size), int(bake.size), int(bake.channels),
                                                         bake.maps[m].data(), srgbChannels, sixteenBit));
            maps.push_back({std::move(bytes), format == "png" ? "image/png" : "image/x-exr"});
        }
        const double encodeSeconds = lap();
        const std::vector<octex::AtlasPrimitiveUvs> uvs = octex::atlasPrimitiveUvs(scene, mesh, atlas);
        OCTEX_RETURN_IF_ERROR(octex::writeAtlasGltf(scene, uvs, maps, role, output));
        const double writeSeconds = lap();

        const octex::TexelDensitySpread spread = octex::texelDensitySpread(atlas);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ctx.info("wrote " + output + ": " + std::to_string(atlas.param.charts.size()) + " charts in " +
                 std::to_string(packing.mapCount) + " map(s) of " + std::to_string(packing.size) + "², " +
                 std::to_string(packing.utilization * 100.0).substr(0, 5) + "% used");
        if (ctx.json()) {
            const octex::cli::Report report = {
                {"input", textureName},
                {"mesh", model},
                {"output", output},
                {"map", octex::toString(role)},
                {"triangles", mesh.triangles.size()},
                {"degenerate_triangles", atlas.segmentation.degenerateTriangles},
                {"charts", atlas.param.charts.size()},
                {"charts_planar", atlas.param.planarCharts},
                {"charts_lscm", atlas.param.lscmCharts},
                {"chart_splits", atlas.param.splits},
                {"maps", packing.mapCount},
                {"size", packing.size},
                {"padding", packing.padding},
                {"texels_per_unit", packing.texelsPerUnit},
                {"utilization", packing.utilization},
                {"stretch", {{"mean", atlas.param.meanStretch}, {"max", atlas.param.maxStretch}}},
                {"texel_density", {{"p5", spread.p5}, {"p95", spread.p95}, {"min", spread.min}, {"max", spread.max}}},
                {"footprint_texels", bake.footprintTexels},
                {"gutter_texels", bake.gutterTexels},
                {"uncoloured_share", uncolouredShare},
                {"phase_seconds",
                 {{"read", readSeconds},
                  {"charts", atlas.seconds[0]},
                  {"maps", atlas.seconds[1]},
                  {"packing", atlas.seconds[2]},
                  {"bake", bakeSeconds},
                  {"encode", encodeSeconds},
                  {"write", writeSeconds}}},
                {"seconds", seconds}};
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
