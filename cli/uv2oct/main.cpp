// uv2oct: converts a UV-textured glTF model's 2D map into an octree texture (paper §5).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "octex/adaptive.h"
#include "octex/gltf_bake.h"
#include "octex/oct_file.h"
#include "octex/uv_fit.h"
#include "octex_cli/command.h"
#include "octex_cli/history.h"
#include "octex_cli/json_report.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_output.h"

namespace {

struct PartConflict {
    std::string part;
    double share = 0.0;  // of the part's surface area
};

struct PartConflicts {
    std::vector<PartConflict> worst;  // the parts with conflicts, largest share first, at most five
    octex::cli::Report json = octex::cli::Report::array();
};

// The conflict report: per part, the share of its surface in cells that must
// show two colours (RasterReport::conflictArea), summed over its surfaces.
PartConflicts partConflicts(const octex::UvBakeJob& job, const octex::RasterReport& raster) {
    std::vector<std::string> order;
    std::map<std::string, std::pair<double, double>> byPart;  // area, conflict area
    for (size_t s = 0; s < job.surfaceParts.size() && s < raster.surfaceArea.size(); ++s) {
        const std::string& part = job.surfaceParts[s];
        if (!byPart.count(part)) order.push_back(part);
        byPart[part].first += raster.surfaceArea[s];
        byPart[part].second += raster.conflictArea[s];
    }
    PartConflicts out;
    std::vector<PartConflict> all;
    for (const std::string& part : order) {
        const auto [area, conflict] = byPart[part];
        const double share = area > 0.0 ? conflict / area : 0.0;
        const octex::TexturePart* placed = nullptr;
        for (const octex::TexturePart& p : job.parts.parts)
            if (p.name == part) placed = &p;
        octex::cli::Report entry = {{"name", part}, {"area", area}, {"conflict_share", share}};
        if (placed) entry["translation"] = placed->translation;
        out.json.push_back(entry);
        if (share > 0.0) all.push_back({part, share});
    }
    std::stable_sort(all.begin(), all.end(),
                     [](const PartConflict& a, const PartConflict& b) { return a.share > b.share; });
    if (all.size() > 5) all.resize(5);
    out.worst = all;
    return out;
}

std::string shortNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

std::string megabytes(double bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
    return text;
}

std::string shareText(double share) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f%%", share * 100.0);
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("uv2oct", "Convert a UV-textured glTF model's 2D map into an octree texture");
    cmd.setFormats({octex::TextureFormat::Oct});
    cmd.addThreads();
    cmd.addJson();
    std::string model, output, mapName = "baseColor";
    int depth = 0;
    bool matchTexels = false, adaptive = false;
    octex::cli::TextureOutputOptions textureOutput;
    double tolerance = octex::kAdaptiveDefaultTolerance;
    const std::map<std::string, octex::GltfMapRole> roles = {
        {"baseColor", octex::GltfMapRole::BaseColor},
        {"emissive", octex::GltfMapRole::Emissive},
        {"metallicRoughness", octex::GltfMapRole::MetallicRoughness},
        {"occlusion", octex::GltfMapRole::Occlusion}};
    CLI::App& app = cmd.app();
    app.add_option("MODEL", model, "glTF model (.gltf or .glb)")->required();
    app.add_option("-o,--output", output, "octree texture to write (.oct, '-' = stdout)")->required();
    auto* depthOption = app.add_option("--depth", depth, "depth of every leaf")->check(CLI::Range(1, octex::kMaxDepth));
    app.add_flag("--match-texels", matchTexels,
                 "the depths whose cells match the maps' texels on the surface (the default): every triangle at "
                 "least at the median texel's depth, deeper where its own texels are finer")
        ->excludes(depthOption);
    bool oneDepth = false;
    app.add_flag("--one-depth", oneDepth, "--match-texels with one depth for the whole model, the median texel's")
        ->excludes(depthOption);
    app.add_option("--map", mapName, "the material map to convert")
        ->check(CLI::IsMember({"baseColor", "emissive", "metallicRoughness", "occlusion"}))
        ->capture_default_str();
    textureOutput.addCompressOption(app);
    app.add_flag(
        "--adaptive", adaptive,
        "merge children that their parent reconstructs within --tolerance: coarse leaves where the map is flat");
    app.add_option("--tolerance", tolerance,
                   "largest change --adaptive may make to a stored value or a look-up on the surface, and the "
                   "colour difference the conflict report counts, per channel, in the stored encoding scaled to "
                   "[0,1] (default 1/255: one 8-bit code value)")
        ->check(octex::cli::finiteNumber(0.0));
    int maxDepth = octex::kMaxDepth;
    app.add_option("--max-depth", maxDepth, "the automatic depth at most this")
        ->check(CLI::Range(1, octex::kMaxDepth))
        ->excludes(depthOption);
    double maxRatio2d = octex::kDefaultMaxRatio2d;
    app.add_option("--max-ratio-2d", maxRatio2d,
                   "the automatic depth makes a texture at most this many times the raw size of the maps it reads "
                   "(estimated before baking; 0: no budget)")
        ->check(octex::cli::finiteNumber(0.0))
        ->excludes(depthOption)
        ->capture_default_str();
    std::string partsName = "material";
    app.add_option("--parts", partsName,
                   "group the triangles into parts moved apart in texture space, by material, glTF mesh or node "
                   "name (none: texture space is the rest pose)")
        ->check(CLI::IsMember({"material", "mesh", "node", "none"}))
        ->capture_default_str();

    bool fit = false;
    app.add_flag("--fit,!--no-fit", fit,
                 "fit the leaf values so the smooth look-up reproduces the map over the surface (least squares, "
                 "a sharper texture at the same leaves: +2.5 to +5.4 dB on the charts) instead of each cell's "
                 "average; off by default, since it loses on some models (WaterBottle -1.8, SheenCloth -2.6 dB; "
                 "DESIGN.md section 7) and costs up to 14x the time; one-depth bakes only (--one-depth or --depth)");

    bool allowOutsidePaths = false;
    app.add_flag("--allow-outside-paths", allowOutsidePaths,
                 "read buffers and maps the model names outside its folder (absolute or ../ URIs; refused by default)");

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        octex::GltfLoadOptions loadOptions;
        loadOptions.allowOutsidePaths = allowOutsidePaths;
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadGltfScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);  // the model, its buffers and maps
        const octex::GltfMapRole role = roles.at(mapName);
        OCTEX_ASSIGN_OR_RETURN(const octex::PartGrouping grouping, octex::parsePartGrouping(partsName));
        octex::UvBakePlan plan;
        plan.parts = grouping;
        plan.maxDepth = maxDepth;
        plan.maxRatio2d = maxRatio2d;
        plan.localDepths = !oneDepth;
        OCTEX_ASSIGN_OR_RETURN(auto job, octex::prepareUvBake(scene, role, depth, plan));
        const octex::DepthBudget& budget = job->budget;
        if (budget.capped())
            ctx.warn(model + ": the size budget (--max-ratio-2d " + shortNumber(maxRatio2d) + ") caps the depth at " +
                     std::to_string(budget.chosenDepth) + ": depth " + std::to_string(budget.wantedDepth) +
                     (budget.baseDepth < budget.chosenDepth
                          ? " (local depths from " + std::to_string(budget.baseDepth) + ")"
                          : "") +
                     " would take about " + megabytes(budget.wantedBytes) + ", against " + megabytes(budget.mapBytes) +
                     " of maps (about " + megabytes(budget.estimatedBytes) +
                     " now; --depth or --max-ratio-2d 0 to go deeper)");
        job->input.conflictTolerance = tolerance;
        if (const int deepest = octex::deepestDepth(job->input); fit && deepest != job->input.depth)
            return octex::Status(octex::Errc::Usage,
                                 model + ": --fit needs leaves of one depth, and its texels ask for depths " +
                                     std::to_string(job->input.depth) + ".." + std::to_string(deepest) +
                                     " (local depths): add --one-depth or --depth N");
        // Opened once the model's files are known, before the work: an output
        // that would replace one of them is refused at once.
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, true));
        octex::RasterReport raster;
        octex::cli::Progress progress = ctx.progress("rasterizing", scene.triangleCount());
        OCTEX_ASSIGN_OR_RETURN(octex::Octree tree, octex::bakeUvMaps(job->input, &raster, [&](uint64_t done, uint64_t) {
                                   progress.update(done);
                               }));
        progress.finish();
        if (raster.skippedDegenerate + raster.skippedNonFinite == raster.triangles)
            return octex::invalidData(model + ": no surface to texture: all " + std::to_string(raster.triangles) +
                                      " triangles are degenerate or not finite");
        if (raster.skippedDegenerate + raster.skippedNonFinite > 0)
            ctx.warn(model + ": skipped " + std::to_string(raster.skippedDegenerate) + " degenerate and " +
                     std::to_string(raster.skippedNonFinite) + " non-finite triangles");
        octex::FitReport fitted;
        if (fit) {
            OCTEX_ASSIGN_OR_RETURN(tree, octex::fitUvMaps(tree, job->input, {}, &fitted));
        }
        octex::AdaptiveReport merged;
        if (adaptive) {
            OCTEX_ASSIGN_OR_RETURN(const auto probes, octex::surfaceCentroids(job->input));
            octex::AdaptiveOptions adaptiveOptions;
            adaptiveOptions.tolerance = tolerance;
            OCTEX_ASSIGN_OR_RETURN(tree, octex::mergeAdaptive(tree, probes, adaptiveOptions, &merged));
        }

        const std::string asset = std::filesystem::path(model).filename().string();
        octex::cli::Report settings = {{"map", mapName},
                                       {"depth", tree.maxDepth()},
                                       {"depth_from", depth                                    ? "--depth"
                                                      : budget.capped()                        ? "--max-ratio-2d"
                                                      : budget.wantedDepth < job->matchedDepth ? "--max-depth"
                                                                                               : "texels"},
                                       {"maps", job->mapNames}};
        if (!depth) settings["depths"] = oneDepth ? "one" : "local";
        settings["values"] = fit ? "fitted" : "averages";
        if (adaptive) settings["adaptive"] = {{"tolerance", tolerance}, {"probes", "surface centroids"}};
        octex::cli::Report metadata = {{"source", {{"asset", asset}, {"mesh_fingerprint", scene.meshFingerprint}}}};
        settings["parts"] = partsName;
        if (grouping != octex::PartGrouping::None)
            metadata["parts"] = octex::cli::Report::parse(octex::partsToJson(job->parts));
        const PartConflicts conflicts = partConflicts(*job, raster);
        for (const PartConflict& c : conflicts.worst) {  // a warning from 1% of a part's surface, else with -v
            const std::string line =
                "conflict: " + (c.part.empty() ? std::string("the model") : "part '" + c.part + "'") + ": " +
                shareText(c.share) +
                " of its surface shares cells with surface facing the other way or of another colour" +
                (grouping == octex::PartGrouping::None ? " (try --parts material)" : "");
            if (c.share >= 0.01)
                ctx.warn(line);
            else
                ctx.info(line);
        }
        OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, settings));
        OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                               octex::cli::writeOctTexture(*out, tree, metadata.dump(), textureOutput));

        const octex::OctreeStats s = tree.stats();
        ctx.info("wrote " + out->name() + ": depth " + std::to_string(tree.maxDepth()) + ", " +
                 std::to_string(s.leaves) + " leaves, " + std::to_string(bytes) + " bytes");
        if (fit)
            ctx.info("fit: " + std::to_string(fitted.samples) + " surface samples, " +
                     std::to_string(fitted.iterations) + " iterations; mean squared error at the samples " +
                     shortNumber(fitted.errorBefore) + " with averages, " + shortNumber(fitted.errorAfter) + " fitted");
        if (adaptive)
            ctx.info("adaptive: " + std::to_string(merged.leavesBefore) + " leaves before, " +
                     std::to_string(merged.leavesAfter) + " after; largest look-up change at the " +
                     std::to_string(merged.probes) + " probes " + std::to_string(merged.maxLookupChange));
        if (ctx.json()) {
            octex::cli::Report levels = octex::cli::Report::array();
            for (int d = 0; d <= std::max(s.deepestLeaf, 0); ++d)
                levels.push_back({{"nodes", s.nodesPerDepth[size_t(d)]}, {"leaves", s.leavesPerDepth[size_t(d)]}});
            octex::cli::Report report = {
                {"model", model},
                {"output", out->name()},
                {"map", mapName},
                {"depth", tree.maxDepth()},
                {"base_depth", job->input.depth},
                {"matched_depth", job->matchedDepth},
                {"budget",
                 {{"max_ratio_2d", maxRatio2d},
                  {"wanted_depth", budget.wantedDepth},
                  {"chosen_depth", budget.chosenDepth},
                  {"base_depth", budget.baseDepth},
                  {"capped", budget.capped()},
                  {"map_bytes", budget.mapBytes},
                  {"estimated_bytes", budget.estimatedBytes},
                  {"wanted_bytes", budget.wantedBytes}}},
                {"median_texel", job->texelSize},
                {"triangles", raster.triangles},
                {"skipped",
                 {{"degenerate", raster.skippedDegenerate},
                  {"non_finite", raster.skippedNonFinite},
                  {"primitives", scene.skippedPrimitives}}},
                {"levels", levels},
                {"parts", conflicts.json},
                {"nodes", s.nodes},
                {"leaves", s.leaves},
                {"bytes", bytes},
                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
            if (fit)
                report["fit"] = {{"samples", fitted.samples},       {"dropped_samples", fitted.droppedSamples},
                                 {"iterations", fitted.iterations}, {"residual", fitted.residual},
                                 {"clamped", fitted.clamped},       {"error_before", fitted.errorBefore},
                                 {"error_after", fitted.errorAfter}};
            if (adaptive) {
                octex::cli::Report merges = octex::cli::Report::array();
                for (const octex::AdaptiveLevel& l : merged.levels)
                    merges.push_back({{"depth", l.depth},
                                      {"candidates", l.candidates},
                                      {"value_rejected", l.valueRejected},
                                      {"lookup_reverted", l.lookupReverted},
                                      {"merged", l.merged},
                                      {"passes", l.passes}});
                report["adaptive"] = {{"tolerance", tolerance},
                                      {"leaves_before", merged.leavesBefore},
                                      {"leaves_after", merged.leavesAfter},
                                      {"held_values_added", merged.heldValuesAdded},
                                      {"probes", merged.probes},
                                      {"max_lookup_change", merged.maxLookupChange},
                                      {"mean_lookup_change", merged.meanLookupChange},
                                      {"levels", merges}};
            }
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
