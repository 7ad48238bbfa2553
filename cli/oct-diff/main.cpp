// oct-diff: how far apart two images, or two octree textures, are (DESIGN.md §12).
//
// Two images: RMSE, PSNR, max error and the share of pixels over a threshold,
// over the pixels either image covers (alpha > 0), RGB, in the images' encoded
// values scaled to [0,1]. Two textures (.oct/.octr) with --mesh: the same over
// Smooth look-ups of both at --points points spread evenly (by area, seeded)
// over the model's rest surface, in the textures' stored encoding; a point
// where either texture has no colour is counted and excluded. --max-rmse turns
// the report into a gate (exit 4).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/image_diff.h"
#include "octex/image_io.h"
#include "octex/lookup.h"
#include "octex/surface_sampling.h"
#include "octex/texture_file.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_input.h"

namespace {

using octex::cli::Report;

constexpr size_t kChunkPoints = size_t(1) << 18;  // surface points looked up per batch

bool isTextureName(const std::string& path) {
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return false;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == "oct" || ext == "octr";
}

/// PSNR as a report value: a number, or "inf" for identical inputs.
Report psnrValue(double psnr) {
    if (std::isinf(psnr)) return psnr > 0 ? "inf" : "-inf";
    return psnr;
}

void addStatistics(Report& r, const octex::ImageDiff& d) {
    r["compared"] = d.compared;
    r["excluded"] = d.excluded;
    r["rmse"] = d.rmse;
    r["psnr"] = psnrValue(d.psnr);
    r["max_error"] = d.maxError;
    r["threshold"] = d.threshold;
    r["over_threshold"] = d.overThreshold;
    r["over_threshold_share"] = d.overThresholdShare;
}

octex::Result<Report> diffImageFiles(const octex::cli::Context& ctx, const std::string& a, const std::string& b,
                                     double threshold) {
    OCTEX_ASSIGN_OR_RETURN(const octex::DiffImage ia, octex::readImageForDiff(a));
    OCTEX_ASSIGN_OR_RETURN(const octex::DiffImage ib, octex::readImageForDiff(b));
    if (ia.image.width != ib.image.width || ia.image.height != ib.image.height)
        return octex::invalidData(b + ": image is " + std::to_string(ib.image.width) + "x" +
                                  std::to_string(ib.image.height) + ", " + a + " is " + std::to_string(ia.image.width) +
                                  "x" + std::to_string(ia.image.height));
    OCTEX_ASSIGN_OR_RETURN(const octex::ImageDiff d, octex::diffImages(ia.image, ib.image, threshold));
    if (d.compared == 0) ctx.warn("neither image covers any pixel (alpha is 0 everywhere): nothing compared");
    Report r;
    r["kind"] = "images";
    r["a"] = a;
    r["b"] = b;
    r["width"] = ia.image.width;
    r["height"] = ia.image.height;
    r["pixels"] = d.total;
    addStatistics(r, d);
    return r;
}

/// RGB of a look-up in the stored encoding (u8/u16 clamped to [0,1] as oct-sample
/// prints them); false where it has no colour. One- and two-channel textures
/// fill R, G and B with their first channel.
bool storedRgb(const octex::ChannelLayout& layout, float* v, float* rgb) {
    if (std::isnan(v[0])) return false;
    octex::toStoredSpace(layout, v);
    const bool integer = layout.type == octex::SampleType::U8 || layout.type == octex::SampleType::U16;
    for (int c = 0; c < 3; ++c) {
        float x = v[layout.channels >= 3 ? c : 0];
        if (integer) x = std::clamp(x, 0.0f, 1.0f);
        rgb[c] = x;
    }
    return true;
}

// The surface points in a texture's space: their barycentric weights on the
// same triangles of the scene moved into it (moveIntoTextureSpace).
void placeSamples(const octex::GltfScene& space, const std::vector<octex::SurfacePoint>& samples,
                  std::vector<double>& xyz) {
    xyz.resize(3 * samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
        const octex::TriangleMesh& mesh = space.primitives[samples[i].mesh].mesh;
        const auto& tri = mesh.triangles[samples[i].triangle];
        for (size_t k = 0; k < 3; ++k) {
            double x = 0.0;
            for (size_t v = 0; v < 3; ++v) x += samples[i].weights[v] * double(mesh.positions[tri[v]][k]);
            xyz[3 * i + k] = x;
        }
    }
}

octex::Result<Report> diffTextureFiles(octex::cli::Context& ctx, const std::string& a, const std::string& b,
                                       const std::string& meshPath, uint64_t points, uint64_t seed, double threshold,
                                       bool allowOutsidePaths) {
    OCTEX_ASSIGN_OR_RETURN(const auto ta, octex::cli::openTexture(ctx, a));
    OCTEX_ASSIGN_OR_RETURN(const auto tb, octex::cli::openTexture(ctx, b));
    const octex::ChannelLayout& la = ta->info().layout;
    const octex::ChannelLayout& lb = tb->info().layout;
    if (la != lb)
        return octex::invalidData(b + ": channel layout " + std::to_string(lb.channels) + "x" +
                                  octex::toString(lb.type) + " " + octex::toString(lb.space) + " " +
                                  octex::toString(lb.role) + " differs from " + a + "'s " +
                                  std::to_string(la.channels) + "x" + octex::toString(la.type) + " " +
                                  octex::toString(la.space) + " " + octex::toString(la.role));
    octex::GltfLoadOptions loadOptions;
    loadOptions.allowOutsidePaths = allowOutsidePaths;
    OCTEX_ASSIGN_OR_RETURN(const octex::GltfScene scene, octex::loadGltfScene(meshPath, loadOptions));
    // The points are spread over the rest surface and placed in each texture's
    // own space (its parts): the same surface points, whatever the layouts.
    octex::GltfScene inA = scene, inB = scene;
    OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*ta, a, inA, meshPath));
    OCTEX_RETURN_IF_ERROR(octex::cli::moveIntoTextureSpace(*tb, b, inB, meshPath));
    std::vector<const octex::TriangleMesh*> meshes;
    for (const octex::GltfPrimitive& prim : scene.primitives) meshes.push_back(&prim.mesh);
    octex::SurfaceSampler sampler(meshes, seed);
    if (sampler.empty()) return octex::invalidData(meshPath + ": no triangle of positive area");

    octex::DiffAccumulator acc(threshold);
    uint64_t noColourA = 0, noColourB = 0;
    std::vector<octex::SurfacePoint> samples;
    std::vector<double> xyz;
    const size_t channels = size_t(la.channels);
    std::vector<float> va, vb;
    octex::cli::Progress progress = ctx.progress("comparing", points);
    for (uint64_t done = 0; done < points;) {
        const size_t n = size_t(std::min<uint64_t>(kChunkPoints, points - done));
        sampler.next(n, samples);
        va.resize(n * channels);
        vb.resize(n * channels);
        placeSamples(inA, samples, xyz);
        OCTEX_RETURN_IF_ERROR(octex::sampleBatch(*ta, xyz.data(), n, octex::Filter::Smooth, va.data()));
        placeSamples(inB, samples, xyz);
        OCTEX_RETURN_IF_ERROR(octex::sampleBatch(*tb, xyz.data(), n, octex::Filter::Smooth, vb.data()));
        for (size_t i = 0; i < n; ++i) {
            float ra[3], rb[3];
            const bool hasA = storedRgb(la, &va[i * channels], ra);
            const bool hasB = storedRgb(lb, &vb[i * channels], rb);
            noColourA += !hasA;
            noColourB += !hasB;
            if (hasA && hasB)
                acc.add(ra, rb);
            else
                acc.exclude();
        }
        done += n;
        progress.advance(n);
    }
    progress.finish();
    const octex::ImageDiff d = acc.result();
    for (const auto& [path, count] : {std::pair{&a, noColourA}, std::pair{&b, noColourB}})
        if (count > 0) {
            char share[32];
            std::snprintf(share, sizeof share, "%.2f%%", 100.0 * double(count) / double(points));
            ctx.warn(*path + ": no colour at " + std::to_string(count) + " of " + std::to_string(points) +
                     " surface points (" + share + "): its root cube or cells do not cover all of " + meshPath);
        }
    if (d.compared == 0)
        return octex::invalidData(meshPath + ": no surface point has colour in both textures: not their model?");
    Report r;
    r["kind"] = "textures";
    r["a"] = a;
    r["b"] = b;
    r["mesh"] = meshPath;
    r["surface_area"] = sampler.area();
    r["points"] = d.total;
    r["seed"] = seed;
    r["filter"] = octex::toString(octex::Filter::Smooth);
    r["no_colour_a"] = noColourA;
    r["no_colour_b"] = noColourB;
    addStatistics(r, d);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-diff", "Compare two images, or two octree textures over a model's surface");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addThreads();
    cmd.addJson();
    std::string a, b, mesh;
    uint64_t points = 1000000, seed = 1;
    double threshold = octex::kDefaultDiffThreshold, maxRmse = -1.0;
    CLI::App& app = cmd.app();
    app.add_option("A", a, "first image, or texture (.oct/.octr, '-' = stdin) with --mesh")->required();
    app.add_option("B", b, "second image, or texture (.oct/.octr, '-' = stdin) with --mesh")->required();
    CLI::Option* meshOpt =
        app.add_option("--mesh", mesh, "compare two textures at points on this model's rest surface (glTF/glb)");
    bool allowOutsidePaths = false;
    app.add_flag("--allow-outside-paths", allowOutsidePaths,
                 "read buffers and maps the model names outside its folder (absolute or ../ URIs; refused by default)")
        ->needs(meshOpt);
    app.add_option("--points", points, "surface points to compare textures at")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40))
        ->capture_default_str();
    app.add_option("--seed", seed, "seed of the surface points")->capture_default_str();
    app.add_option("--threshold", threshold,
                   "a pixel (point) is over the threshold when a channel's error exceeds it [0,1]")
        ->check(octex::cli::finiteNumber(0.0, 1.0))
        ->capture_default_str();
    app.add_option("--max-rmse", maxRmse, "exit 4 when the RMSE exceeds E (same units)")
        ->check(octex::cli::finiteNumber(0.0));
    app.footer(
        "Images: over the pixels either image covers (alpha > 0), R G B, in the images'\n"
        "encoded values scaled to [0,1] (an 8-bit code over 255). PSNR = 20 log10(1/RMSE),\n"
        "'inf' when the images are equal. Textures (with --mesh): Smooth look-ups of both at\n"
        "the same points spread by area over the model's rest surface, in the textures'\n"
        "stored encoding; points where either has no colour are excluded and counted\n"
        "(a warning; an error when no point is left).\n"
        "The default threshold is half an 8-bit code value (0.5/255).\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (a == "-" && b == "-") return octex::cli::usageError("A and B cannot both be stdin");
        Report report;
        if (mesh.empty()) {
            for (const std::string* path : {&a, &b}) {
                if (*path == "-") return octex::cli::usageError("images cannot be read from stdin: name a file");
                if (isTextureName(*path))
                    return octex::cli::usageError(*path + ": comparing textures needs --mesh MODEL.gltf");
            }
            OCTEX_ASSIGN_OR_RETURN(report, diffImageFiles(ctx, a, b, threshold));
        } else {
            OCTEX_ASSIGN_OR_RETURN(report,
                                   diffTextureFiles(ctx, a, b, mesh, points, seed, threshold, allowOutsidePaths));
        }
        const double rmse = report["rmse"].get<double>();
        const bool over = maxRmse >= 0.0 && !(rmse <= maxRmse);
        if (maxRmse >= 0.0) {
            report["max_rmse"] = maxRmse;
            report["gate"] = over ? "failed" : "passed";
        }
        octex::cli::printReport(ctx, report);
        if (over) ctx.failGate("rmse " + std::to_string(rmse) + " exceeds --max-rmse " + std::to_string(maxRmse));
        return octex::Status::ok();
    });
}
