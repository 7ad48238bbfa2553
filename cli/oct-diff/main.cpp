// oct-diff: how far apart two images, or two octree textures, are (DESIGN.md §12).
//
// Two images: RMSE, PSNR, max error and the share of pixels over a threshold,
// over the pixels either image covers (alpha > 0), RGB, in the images' encoded
// values scaled to [0,1]. Two textures (.oct/.octr) with --mesh: the same over
// Smooth look-ups of both at --points points spread evenly (by area, seeded)
// over the model's rest surface, in the textures' stored encoding; a point
// where either texture has no colour is counted and excluded. Two normal
// textures (the "normal" metadata member) are compared by the angle between
// their unit normals (unbiasNormal) at those points instead: mean and max in
// degrees; a normal texture against another is refused. --max-rmse turns the
// report into a gate (exit 4; colour only).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/image_diff.h"
#include "octex/image_io.h"
#include "octex/lookup.h"
#include "octex/normal_map.h"
#include "octex/scene_read.h"
#include "octex/surface_sampling.h"
#include "octex/texture_file.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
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

/// The unit normal of a normal texture's look-up (three biased channels), or
/// nothing where it has none (no colour, or (nearly) zero: unbiasNormal).
std::optional<std::array<float, 3>> normalOf(const float* biased) {
    const std::array<float, 3> n = octex::unbiasNormal(biased);
    if (n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f) return std::nullopt;
    return n;
}

/// The angles between unit normals at the points compared.
class AngleAccumulator {
public:
    void add(const std::array<float, 3>& na, const std::array<float, 3>& nb) {
        const double cosine = double(na[0]) * nb[0] + double(na[1]) * nb[1] + double(na[2]) * nb[2];
        const double degrees = std::acos(std::clamp(cosine, -1.0, 1.0)) * (180.0 / 3.14159265358979323846);
        m_sum += degrees;
        m_max = std::max(m_max, degrees);
        ++m_count;
    }
    uint64_t count() const { return m_count; }
    double meanDegrees() const { return m_count ? m_sum / double(m_count) : 0.0; }
    double maxDegrees() const { return m_max; }

private:
    double m_sum = 0.0, m_max = 0.0;
    uint64_t m_count = 0;
};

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
                                       const octex::GltfLoadOptions& loadOptions) {
    OCTEX_ASSIGN_OR_RETURN(const auto ta, octex::cli::openTexture(ctx, a));
    OCTEX_ASSIGN_OR_RETURN(const auto tb, octex::cli::openTexture(ctx, b));
    const octex::ChannelLayout& la = ta->info().layout;
    const octex::ChannelLayout& lb = tb->info().layout;
    OCTEX_ASSIGN_OR_RETURN(const bool normalA, octex::cli::isNormalTextureFile(*ta, a));
    OCTEX_ASSIGN_OR_RETURN(const bool normalB, octex::cli::isNormalTextureFile(*tb, b));
    if (normalA != normalB)
        return octex::invalidData((normalA ? a : b) + " is a normal texture and " + (normalA ? b : a) +
                                  " is not: a normal texture compares with normal textures only");
    const bool normals = normalA;
    if (la != lb && !normals)
        return octex::invalidData(b + ": channel layout " + std::to_string(lb.channels) + "x" +
                                  octex::toString(lb.type) + " " + octex::toString(lb.space) + " " +
                                  octex::toString(lb.role) + " differs from " + a + "'s " +
                                  std::to_string(la.channels) + "x" + octex::toString(la.type) + " " +
                                  octex::toString(la.space) + " " + octex::toString(la.role));
    OCTEX_ASSIGN_OR_RETURN(const octex::GltfScene scene, octex::loadScene(meshPath, loadOptions));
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
    AngleAccumulator angles;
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
        for (size_t i = 0; normals && i < n; ++i) {
            const std::optional<std::array<float, 3>> na = normalOf(&va[i * channels]),
                                                      nb = normalOf(&vb[i * channels]);
            noColourA += !na;
            noColourB += !nb;
            if (na && nb) angles.add(*na, *nb);
        }
        for (size_t i = 0; !normals && i < n; ++i) {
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
    const char* what = normals ? "no normal" : "no colour";
    for (const auto& [path, count] : {std::pair{&a, noColourA}, std::pair{&b, noColourB}})
        if (count > 0) {
            char share[32];
            std::snprintf(share, sizeof share, "%.2f%%", 100.0 * double(count) / double(points));
            ctx.warn(*path + ": " + what + " at " + std::to_string(count) + " of " + std::to_string(points) +
                     " surface points (" + share + "): its root cube or cells do not cover all of " + meshPath);
        }
    if ((normals ? angles.count() : d.compared) == 0)
        return octex::invalidData(meshPath + ": no surface point has " + (normals ? "a normal" : "colour") +
                                  " in both textures: not their model?");
    Report r;
    r["kind"] = normals ? "normal textures" : "textures";
    r["a"] = a;
    r["b"] = b;
    r["mesh"] = meshPath;
    r["surface_area"] = sampler.area();
    r["points"] = normals ? points : d.total;
    r["seed"] = seed;
    r["filter"] = octex::toString(octex::Filter::Smooth);
    if (normals) {
        r["no_normal_a"] = noColourA;
        r["no_normal_b"] = noColourB;
        r["compared"] = angles.count();
        r["excluded"] = points - angles.count();
        r["mean_angle_degrees"] = angles.meanDegrees();
        r["max_angle_degrees"] = angles.maxDegrees();
        return r;
    }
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
    octex::cli::ModelFlags modelFlags;
    modelFlags.add(app, meshOpt);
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
        "(a warning; an error when no point is left). Two normal textures (the \"normal\" metadata\n"
        "member, formats/oct/SPEC.md 4.4) are compared by the angle between their unit normals at\n"
        "those points: mean_angle_degrees, max_angle_degrees (--threshold and --max-rmse do not\n"
        "apply); a normal texture against one that is not is refused (exit 1).\n"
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
            OCTEX_ASSIGN_OR_RETURN(report, diffTextureFiles(ctx, a, b, mesh, points, seed, threshold,
                                                            modelFlags.loadOptions()));
        }
        if (!report.contains("rmse")) {  // normal textures: angles
            if (maxRmse >= 0.0)
                return octex::cli::usageError("--max-rmse: normal textures are compared by angle, not by RMSE");
            octex::cli::printReport(ctx, report);
            return octex::Status::ok();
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
