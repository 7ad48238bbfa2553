// uv2oct: converts a UV-textured glTF model's 2D map into an octree texture (paper §5).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "octex/adaptive.h"
#include "octex/gltf_bake.h"
#include "octex/interpolate_averages.h"
#include "octex/normal_texture.h"
#include "octex/oct_file.h"
#include "octex/scene_read.h"
#include "octex/stream.h"
#include "octex/uv_fit.h"
#include "octex_cli/command.h"
#include "octex_cli/history.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_output.h"
#include "octex_cli/texture_set.h"

namespace {

// Merging to the size budget (DESIGN.md section 7): where the budget caps the
// depths, cells finer than the texels are baked within this many times the
// budget, and merged where flat (merging took 2.5-3x off the shared models' bakes at the
// default tolerance), the result kept when it fits the budget.
constexpr double kMergeHeadroom = 4.0;
// ... and with cells this many levels finer than the texels (normal maps keep
// their own extra levels): the quadratic B-spline over cells of half a texel
// keeps 66% of the texels' Nyquist frequency, against 16% at one texel.
constexpr int kMergeExtraDepth = 1;
// ... unless that bake's estimated raw size passes this: its peak memory is
// about 100 bytes per leaf, 20x its raw size, so about 1.3 GB here.
constexpr double kMergeGuardBytes = 64.0 * 1024 * 1024;

// The peak memory of a bake per leaf it makes, for the check before it starts
// (--max-memory-mb): measured at 181 bytes (average values), 204-268 (interpolated,
// WaterBottle's decoded map included) and about 2.8 kB (fitted, mixed depths).
constexpr double kPeakBytesPerLeaf = 256.0;
constexpr double kFitPeakBytesPerLeaf = 3072.0;

// One job baked: one tree per role, with the reports of each step.
struct BakedSet {
    std::vector<octex::Octree> trees;
    octex::RasterReport raster;
    std::vector<octex::FitReport> fitted;
    std::vector<octex::InterpolateReport> interpolated;
    std::vector<octex::AdaptiveReport> merges;
    bool merged = false;  // merged where flat (--adaptive, or to the budget)
};

// What merging to the budget did.
struct MergeAttempt {
    bool tried = false, kept = false;
    int depth = 0;                // the deepest depth of the bake before the merge
    double estimatedBytes = 0.0;  // its estimated raw size
    double bytes = 0.0;           // the merged textures' raw .oct size
    int cappedDepth = 0;          // when kept: the deepest depth the budget alone gave
};

// The raw (uncompressed) .oct size of `tree`, its metadata aside.
octex::Result<uint64_t> rawOctBytes(const octex::Octree& tree) {
    octex::CountingOutputStream counter;
    OCTEX_RETURN_IF_ERROR(octex::writeOct(counter, tree, "{}"));
    return counter.bytesWritten();
}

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

// The roles --map names: one, several joined by commas, or "all" (every role
// the model's materials have a map of). Usage naming the bad role.
octex::Result<std::vector<octex::GltfMapRole>> mapRoles(const std::string& text, const octex::GltfScene& scene,
                                                        const std::string& model) {
    const octex::GltfMapRole every[] = {octex::GltfMapRole::BaseColor, octex::GltfMapRole::Emissive,
                                        octex::GltfMapRole::MetallicRoughness, octex::GltfMapRole::Occlusion,
                                        octex::GltfMapRole::Normal};
    if (text == "all") {
        std::vector<octex::GltfMapRole> roles = octex::mapRolesOf(scene);
        if (roles.empty()) return octex::invalidData(model + ": no material has a map");
        return roles;
    }
    std::vector<octex::GltfMapRole> roles;
    size_t begin = 0;
    while (begin <= text.size()) {
        const size_t end = std::min(text.find(',', begin), text.size());
        const std::string name = text.substr(begin, end - begin);
        const auto* found = std::find_if(std::begin(every), std::end(every),
                                         [&](octex::GltfMapRole r) { return name == octex::toString(r); });
        if (found == std::end(every))
            return octex::cli::usageError("--map " + text + ": '" + name +
                                          "' is not baseColor, emissive, metallicRoughness, occlusion, normal or all");
        if (std::find(roles.begin(), roles.end(), *found) != roles.end())
            return octex::cli::usageError("--map " + text + ": '" + name + "' is named twice");
        roles.push_back(*found);
        begin = end + 1;
    }
    return roles;
}

// The output of each role: -o with {role} replaced by the role's name
// (texture_set.h). Usage when several roles would write one file.
octex::Result<std::vector<std::string>> outputPaths(const std::string& pattern,
                                                    const std::vector<octex::GltfMapRole>& roles) {
    if (!octex::cli::isTextureSet(pattern) && roles.size() > 1)
        return octex::cli::usageError("-o " + pattern + ": " + std::to_string(roles.size()) +
                                      " maps need an output pattern with {role} (e.g. OUT.{role}.oct)");
    std::vector<std::string> paths;
    for (octex::GltfMapRole role : roles) paths.push_back(octex::cli::textureOfRole(pattern, octex::toString(role)));
    return paths;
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
    CLI::App& app = cmd.app();
    app.add_option("MODEL", model, "glTF model (.gltf or .glb)")->required();
    app.add_option("-o,--output", output,
                   "octree texture to write (.oct, '-' = stdout); with several maps a pattern with {role}, "
                   "replaced by each map's role (OUT.{role}.oct)")
        ->required();
    auto* depthOption = app.add_option("--depth", depth, "depth of every leaf")->check(CLI::Range(1, octex::kMaxDepth));
    app.add_flag("--match-texels", matchTexels,
                 "the depths whose cells match the maps' texels on the surface (the default): every triangle at "
                 "least at the median texel's depth, deeper where its own texels are finer")
        ->excludes(depthOption);
    bool oneDepth = false;
    app.add_flag("--one-depth", oneDepth, "--match-texels with one depth for the whole model, the median texel's")
        ->excludes(depthOption);
    app.add_option("--map", mapName,
                   "the material maps to convert: a role (baseColor, emissive, metallicRoughness, occlusion, "
                   "normal), several joined by commas, or all (every role a material has a map of); several maps "
                   "share one rasterization, texture space and depths, chosen from all of their texels. normal: "
                   "tangent-space normal maps become texture-space unit normals (formats/oct/SPEC.md 4.4)")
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
    int normalExtraDepth = octex::kNormalExtraDepth;
    app.add_option("--normal-extra-depth", normalExtraDepth,
                   "the automatic depth bakes a normal map's triangles this many levels deeper than their texels "
                   "match (cells finer than the texels: lighting shows their detail), within --max-depth and "
                   "--max-ratio-2d; in a set every role of those triangles (DESIGN.md section 7.2)")
        ->check(CLI::Range(0, 4))
        ->excludes(depthOption)
        ->capture_default_str();
    std::string partsName = "material";
    app.add_option("--parts", partsName,
                   "group the triangles into parts moved apart in texture space, by material, glTF mesh or node "
                   "name (none: texture space is the rest pose)")
        ->check(CLI::IsMember({"material", "mesh", "node", "none"}))
        ->capture_default_str();

    std::string values = "interpolate";
    CLI::Option* valuesOption =
        app.add_option("--values", values,
                       "what the leaves hold: the map's average over the surface in the cell (average, the paper's), "
                       "values whose smooth look-up at each cell's centroid of surface gives back that average "
                       "(interpolate: sharper at the same leaves and bytes, +0.3 to +6.1 dB on every shared model, "
                       "about 1.4x the time of averages), or values fitted by least squares to the map over the "
                       "surface (fit: sharper still on hard-edged charts, but it loses on curved surfaces whose "
                       "samples are too few and costs up to 20x the time and 12 GB; DESIGN.md section 7)")
            ->check(CLI::IsMember({"average", "interpolate", "fit"}))
            ->capture_default_str();
    bool mergeToBudget = true;
    app.add_flag(
        "--merge-to-budget,!--no-merge-to-budget", mergeToBudget,
        "where the size budget caps the automatic depths, first bake cells one level finer than the "
        "texels within 4x the budget (up to an estimated 64 MB), merge them where flat as --adaptive does, and keep that "
        "when it fits the budget (the default, for one map; DESIGN.md section 7)");
    bool fitFlag = false, noFitFlag = false;
    app.add_flag("--fit", fitFlag, "the same as --values fit")->excludes(valuesOption);
    app.add_flag("--no-fit", noFitFlag, "the same as --values average")->excludes(valuesOption)->excludes("--fit");

    uint64_t maxMemoryMb = 16384;
    app.add_option("--max-memory-mb", maxMemoryMb,
                   "refuse a bake estimated, before it starts, to take more than this in memory at its peak (about "
                   "256 bytes a leaf, 3 kB with --values fit), and stop one whose cells outgrow it")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 30))
        ->capture_default_str();

    octex::cli::ModelFlags modelFlags;
    modelFlags.add(app);

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        const auto start = std::chrono::steady_clock::now();
        if (fitFlag) values = "fit";
        if (noFitFlag) values = "average";
        const bool fit = values == "fit", interpolate = values == "interpolate";
        octex::GltfLoadOptions loadOptions = modelFlags.loadOptions();
        OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadScene(model, loadOptions));
        for (const std::string& file : scene.files) ctx.noteInput(file);  // the model, its buffers and maps
        OCTEX_ASSIGN_OR_RETURN(const std::vector<octex::GltfMapRole> roles, mapRoles(mapName, scene, model));
        OCTEX_ASSIGN_OR_RETURN(const std::vector<std::string> outputs, outputPaths(output, roles));
        OCTEX_ASSIGN_OR_RETURN(const octex::PartGrouping grouping, octex::parsePartGrouping(partsName));
        octex::UvBakePlan plan;
        plan.parts = grouping;
        plan.maxDepth = maxDepth;
        plan.maxRatio2d = maxRatio2d;
        plan.localDepths = !oneDepth;
        plan.normalExtraDepth = normalExtraDepth;
        OCTEX_ASSIGN_OR_RETURN(auto job, octex::prepareUvBake(scene, roles, depth, plan));
        const size_t maxMemoryBytes = size_t(maxMemoryMb) << 20;
        for (octex::BakeInput& in : job->inputs) {
            in.conflictTolerance = tolerance;
            in.limits.maxMemoryBytes = maxMemoryBytes;
        }
        {  // before any cell is made: a farm job must not find out at 10 GB
            const double leaves = octex::estimateLeaves(job->inputs);
            const double perLeaf = fit ? kFitPeakBytesPerLeaf : kPeakBytesPerLeaf;
            if (leaves * perLeaf > double(maxMemoryBytes))
                return octex::limitExceeded(model + ": depth " + std::to_string(octex::deepestDepth(job->inputs)) +
                                            " makes about " + shortNumber(std::round(leaves)) + " leaves, about " +
                                            megabytes(leaves * perLeaf) + " at the bake's peak, over --max-memory-mb " +
                                            std::to_string(maxMemoryMb) +
                                            ": give a smaller --depth (or --max-depth), or a larger --max-memory-mb");
        }
        // Opened once the model's files are known, before the work: an output
        // that would replace one of them is refused at once.
        std::vector<std::unique_ptr<octex::cli::AtomicOutput>> outs;
        for (const std::string& path : outputs) {
            OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(path, true));
            outs.push_back(std::move(out));
        }

        // A job baked: rasterized, its values (--values), merged where flat when `merge`.
        auto bakeSet = [&](const octex::UvBakeJob& j, const octex::GltfScene& s,
                           bool merge) -> octex::Result<BakedSet> {
            BakedSet b;
            b.merged = merge;
            // One centroid per leaf of the bake (every texture of the set has the same
            // leaves): the points interpolated values are interpolated at, and the
            // probes the merge checks.
            std::vector<std::array<double, 3>> centroids;
            octex::cli::Progress progress = ctx.progress("rasterizing", s.triangleCount());
            OCTEX_ASSIGN_OR_RETURN(b.trees,
                                   octex::bakeUvMapSet(
                                       j.inputs, &b.raster, [&](uint64_t done, uint64_t) { progress.update(done); },
                                       interpolate || merge ? &centroids : nullptr));
            progress.finish();
            if (b.raster.skippedDegenerate + b.raster.skippedNonFinite == b.raster.triangles)
                return octex::invalidData(model + ": no surface to texture: all " + std::to_string(b.raster.triangles) +
                                          " triangles are degenerate or not finite");
            b.fitted.resize(b.trees.size());
            b.interpolated.resize(b.trees.size());
            b.merges.resize(b.trees.size());
            for (size_t x = 0; x < b.trees.size(); ++x) {
                octex::Octree& tree = b.trees[x];
                if (fit) {
                    OCTEX_ASSIGN_OR_RETURN(tree, octex::fitUvMaps(tree, j.inputs[x], {}, &b.fitted[x]));
                }
                if (interpolate) {  // its error figures (a pass of look-ups) only for -v and --json
                    const bool measured = ctx.json() || ctx.verbosity() == octex::cli::Verbosity::Verbose;
                    OCTEX_ASSIGN_OR_RETURN(tree, octex::interpolateAverages(tree, centroids, {},
                                                                            measured ? &b.interpolated[x] : nullptr));
                }
                if (merge) {
                    octex::AdaptiveOptions adaptiveOptions;
                    adaptiveOptions.tolerance = tolerance;
                    OCTEX_ASSIGN_OR_RETURN(tree, octex::mergeAdaptive(tree, centroids, adaptiveOptions, &b.merges[x]));
                }
            }
            return b;
        };

        // Where the budget caps the depths: the texels' depths within kMergeHeadroom
        // times the budget, merged where flat, kept when that fits the budget.
        MergeAttempt attempt;
        std::unique_ptr<octex::GltfScene> mergedScene;  // what the merged job's meshes point into
        std::optional<BakedSet> baked;
        // Not with --values fit unless asked: the fit of the deeper bake costs 20x its time.
        // Not for a set of maps: the merge is per texture, and a set's textures share their cells.
        const bool tryMerge = mergeToBudget && roles.size() == 1 && (!fit || app.count("--merge-to-budget") > 0);
        if (tryMerge && !depth && maxRatio2d > 0.0 && job->budget.capped()) {
            mergedScene = std::make_unique<octex::GltfScene>();
            OCTEX_ASSIGN_OR_RETURN(*mergedScene, octex::loadScene(model, loadOptions));
            octex::UvBakePlan roomier = plan;
            roomier.maxRatio2d = maxRatio2d * kMergeHeadroom;
            roomier.colourExtraDepth = kMergeExtraDepth;
            OCTEX_ASSIGN_OR_RETURN(auto deeper, octex::prepareUvBake(*mergedScene, roles, 0, roomier));
            attempt.depth = deeper->budget.chosenDepth;
            attempt.estimatedBytes = deeper->budget.estimatedBytes;
            if (deeper->budget.estimatedBytes > job->budget.estimatedBytes &&
                deeper->budget.estimatedBytes <= kMergeGuardBytes) {
                for (octex::BakeInput& in : deeper->inputs) {
                    in.conflictTolerance = tolerance;
                    in.limits.maxMemoryBytes = maxMemoryBytes;
                }
                OCTEX_ASSIGN_OR_RETURN(BakedSet b, bakeSet(*deeper, *mergedScene, true));
                attempt.tried = true;
                for (const octex::Octree& tree : b.trees) {
                    OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes, rawOctBytes(tree));
                    attempt.bytes += double(bytes);
                }
                attempt.kept = attempt.bytes <= maxRatio2d * job->budget.mapBytes;
                ctx.info(model + ": cells one level finer than the texels within " + shortNumber(kMergeHeadroom) +
                         "x the size budget (depth " + std::to_string(attempt.depth) + "), merged where flat: " +
                         megabytes(attempt.bytes) + (attempt.kept ? ", within" : ", over") + " the budget of " +
                         megabytes(maxRatio2d * job->budget.mapBytes) + (attempt.kept ? ": kept" : ": not kept"));
                if (attempt.kept) {
                    attempt.cappedDepth = job->budget.chosenDepth;
                    job = std::move(deeper);
                    baked = std::move(b);
                }
            }
        }
        if (!baked) {
            OCTEX_ASSIGN_OR_RETURN(BakedSet b, bakeSet(*job, scene, adaptive));
            baked = std::move(b);
        }
        const octex::RasterReport& raster = baked->raster;
        std::vector<octex::Octree>& trees = baked->trees;
        const bool merged = baked->merged;

        const octex::DepthBudget& budget = job->budget;
        if (budget.capped()) {
            std::string finer;  // why the depth asked for is deeper than the texels'
            if (budget.wantedDepth > budget.texelDepth) {
                const bool normals = std::find(roles.begin(), roles.end(), octex::GltfMapRole::Normal) != roles.end();
                finer = std::string(" (cells finer than the texels: ") +
                        (attempt.kept ? "one level, to merge where flat" : "") + (attempt.kept && normals ? ", " : "") +
                        (normals ? "normal maps " + std::to_string(normalExtraDepth) + " levels" : "") + ")";
            }
            const std::string line =
                model + ": the size budget (--max-ratio-2d " + shortNumber(maxRatio2d) + ") caps the depth at " +
                std::to_string(budget.chosenDepth) + ": depth " + std::to_string(budget.wantedDepth) +
                (budget.baseDepth < budget.chosenDepth ? " (local depths from " + std::to_string(budget.baseDepth) + ")"
                                                       : "") +
                finer + " would take about " + megabytes(budget.wantedBytes) + ", against " +
                megabytes(budget.mapBytes) + " of maps (about " +
                megabytes(attempt.kept ? attempt.bytes : budget.estimatedBytes) +
                (attempt.kept ? ", merged where flat from a bake within " + shortNumber(kMergeHeadroom) + "x the budget"
                              : " now") +
                "; --depth or --max-ratio-2d 0 to go deeper)";
            // A warning when the texels themselves ask for more; only the normal maps' extra levels: with -v.
            if (budget.chosenDepth < budget.texelDepth)
                ctx.warn(line);
            else
                ctx.info(line);
        }
        if (raster.skippedDegenerate + raster.skippedNonFinite > 0)
            ctx.warn(model + ": skipped " + std::to_string(raster.skippedDegenerate) + " degenerate and " +
                     std::to_string(raster.skippedNonFinite) + " non-finite triangles");
        const std::string asset = std::filesystem::path(model).filename().string();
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
        octex::cli::Report roleNames = octex::cli::Report::array();
        for (octex::GltfMapRole role : roles) roleNames.push_back(octex::toString(role));

        octex::cli::Report textures = octex::cli::Report::array();
        for (size_t x = 0; x < trees.size(); ++x) {
            octex::Octree& tree = trees[x];
            const octex::BakeInput& input = job->inputs[x];
            const std::string role = octex::toString(roles[x]);
            const octex::FitReport& fitted = baked->fitted[x];
            const octex::InterpolateReport& interpolated = baked->interpolated[x];
            const octex::AdaptiveReport& adaptiveReport = baked->merges[x];

            octex::cli::Report settings = {{"map", role},
                                           {"depth", tree.maxDepth()},
                                           {"depth_from", depth             ? "--depth"
                                                          : attempt.kept    ? "--max-ratio-2d, merged"
                                                          : budget.capped() ? "--max-ratio-2d"
                                                          : budget.wantedDepth < job->matchedDepth ? "--max-depth"
                                                                                                   : "texels"},
                                           {"maps", job->mapNames[x]}};
            if (roles.size() > 1) settings["set"] = roleNames;  // the depths see every role's maps
            if (!depth) settings["depths"] = oneDepth ? "one" : "local";
            settings["values"] = fit ? "fitted" : interpolate ? "interpolated" : "averages";
            if (merged)
                settings["adaptive"] = {{"tolerance", tolerance},
                                        {"probes", "surface centroids"},
                                        {"by", attempt.kept ? "the size budget" : "--adaptive"}};
            octex::cli::Report metadata = {{"source", {{"asset", asset}, {"mesh_fingerprint", scene.meshFingerprint}}}};
            if (scene.subdividedPrimitives > 0) settings["subdivision"] = octex::cli::subdivisionSettings(scene);
            settings["parts"] = partsName;
            if (grouping != octex::PartGrouping::None)
                metadata["parts"] = octex::cli::Report::parse(octex::partsToJson(job->parts));
            if (input.normals) metadata["normal"] = octex::cli::Report::parse(octex::normalMemberJson());
            OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, settings));
            octex::cli::AtomicOutput& out = *outs[x];
            OCTEX_ASSIGN_OR_RETURN(const uint64_t bytes,
                                   octex::cli::writeOctTexture(out, tree, metadata.dump(), textureOutput));

            const octex::OctreeStats s = tree.stats();
            ctx.info("wrote " + out.name() + ": " + role + ", depth " + std::to_string(tree.maxDepth()) + ", " +
                     std::to_string(s.leaves) + " leaves, " + std::to_string(bytes) + " bytes");
            if (fit)
                ctx.info("fit: " + role + ": " + std::to_string(fitted.samples) + " surface samples, " +
                         std::to_string(fitted.iterations) + " iterations; mean squared error at the samples " +
                         shortNumber(fitted.errorBefore) + " with averages, " + shortNumber(fitted.errorAfter) +
                         " fitted");
            if (interpolate)
                ctx.info("interpolate: " + role + ": " + std::to_string(interpolated.points) + " cell centroids, " +
                         std::to_string(interpolated.clamped) + " values clamped; mean error of the look-up at them " +
                         shortNumber(interpolated.errorBefore) + " with averages, " +
                         shortNumber(interpolated.errorAfter) + " interpolated");
            if (merged)
                ctx.info("adaptive: " + role + ": " + std::to_string(adaptiveReport.leavesBefore) + " leaves before, " +
                         std::to_string(adaptiveReport.leavesAfter) + " after; largest look-up change at the " +
                         std::to_string(adaptiveReport.probes) + " probes " +
                         std::to_string(adaptiveReport.maxLookupChange));
            octex::cli::Report levels = octex::cli::Report::array();
            for (int d = 0; d <= std::max(s.deepestLeaf, 0); ++d)
                levels.push_back({{"nodes", s.nodesPerDepth[size_t(d)]}, {"leaves", s.leavesPerDepth[size_t(d)]}});
            octex::cli::Report entry = {{"map", role},      {"output", out.name()}, {"depth", tree.maxDepth()},
                                        {"levels", levels}, {"nodes", s.nodes},     {"leaves", s.leaves},
                                        {"bytes", bytes}};
            if (interpolate)
                entry["interpolate"] = {{"points", interpolated.points},
                                        {"unsampled", interpolated.unsampled},
                                        {"clamped", interpolated.clamped},
                                        {"error_before", interpolated.errorBefore},
                                        {"error_after", interpolated.errorAfter}};
            if (fit)
                entry["fit"] = {{"samples", fitted.samples},        {"dropped_samples", fitted.droppedSamples},
                                {"iterations", fitted.iterations},  {"residual", fitted.residual},
                                {"clamped", fitted.clamped},        {"error_before", fitted.errorBefore},
                                {"error_after", fitted.errorAfter}, {"held_values", fitted.heldValues}};
            if (merged) {
                octex::cli::Report merges = octex::cli::Report::array();
                for (const octex::AdaptiveLevel& l : adaptiveReport.levels)
                    merges.push_back({{"depth", l.depth},
                                      {"candidates", l.candidates},
                                      {"value_rejected", l.valueRejected},
                                      {"lookup_reverted", l.lookupReverted},
                                      {"merged", l.merged},
                                      {"passes", l.passes}});
                entry["adaptive"] = {{"tolerance", tolerance},
                                     {"leaves_before", adaptiveReport.leavesBefore},
                                     {"leaves_after", adaptiveReport.leavesAfter},
                                     {"held_values_added", adaptiveReport.heldValuesAdded},
                                     {"probes", adaptiveReport.probes},
                                     {"max_lookup_change", adaptiveReport.maxLookupChange},
                                     {"mean_lookup_change", adaptiveReport.meanLookupChange},
                                     {"levels", merges}};
            }
            textures.push_back(entry);
        }

        if (ctx.json()) {
            // The first texture's figures at the top, as a one-map run has them; every texture's in "textures".
            const octex::cli::Report& first = textures[0];
            octex::cli::Report report = {
                {"model", model},
                {"output", first["output"]},
                {"map", mapName},
                {"roles", roleNames},
                {"depth", first["depth"]},
                {"base_depth", job->input().depth},
                {"matched_depth", job->matchedDepth},
                {"budget",
                 {{"max_ratio_2d", maxRatio2d},
                  {"wanted_depth", budget.wantedDepth},
                  {"chosen_depth", budget.chosenDepth},
                  {"base_depth", budget.baseDepth},
                  {"capped", budget.capped()},
                  {"map_bytes", budget.mapBytes},
                  {"estimated_bytes", budget.estimatedBytes},
                  {"wanted_bytes", budget.wantedBytes},
                  {"normal_extra_depth", normalExtraDepth},
                  {"extra_depth", budget.extraDepth},
                  {"texel_depth", budget.texelDepth},
                  {"merge",
                   {{"tried", attempt.tried},
                    {"kept", attempt.kept},
                    {"depth", attempt.depth},
                    {"estimated_bytes", attempt.estimatedBytes},
                    {"bytes", attempt.bytes},
                    {"capped_depth", attempt.cappedDepth}}}}},
                {"median_texel", job->texelSize},
                {"triangles", raster.triangles},
                {"skipped",
                 {{"degenerate", raster.skippedDegenerate},
                  {"non_finite", raster.skippedNonFinite},
                  {"primitives", scene.skippedPrimitives}}},
                {"levels", first["levels"]},
                {"parts", conflicts.json},
                {"nodes", first["nodes"]},
                {"leaves", first["leaves"]},
                {"bytes", first["bytes"]},
                {"textures", textures},
                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
            if (first.contains("fit")) report["fit"] = first["fit"];
            if (first.contains("interpolate")) report["interpolate"] = first["interpolate"];
            if (first.contains("adaptive")) report["adaptive"] = first["adaptive"];
            octex::cli::printJsonReport(ctx, report);
        }
        return octex::Status::ok();
    });
}
