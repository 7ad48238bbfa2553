// oct-sample: point look-ups of an octree texture, for scripts and tests (DESIGN.md §12).
//
// Points (texture space) come as `x y z` text lines, or with --binary as float64
// little-endian triples; each gives one value: a text line of %.6g channel values
// ("nan" in every channel where there is no colour), or with --binary float32
// little-endian channels. Values are in the texture's stored colour space
// (toStoredSpace) unless --linear; u8/u16 textures give [0,1], f16/f32 are unclamped.
// A normal texture (its metadata's "normal" member) gives unit normals instead:
// the three components of unbiasNormal() of the look-up (normal_map.h), "nan" in
// every one where it has no colour or the filtered normal is (nearly) zero.
//
// --width W looks every point up averaged over a footprint W texture-space units
// across (Sampler::sample with a width, lookup.h); a .oct gets its mip values
// computed in memory first. One width for all points: a fourth column is an error.
//
// Points stream through in chunks: a chunk is read and checked whole, looked up in
// parallel (sampleBatch: the same values for any --threads), formatted in parallel
// and written in point order. A bad point line stops the run before its chunk is
// written; to stdout, the values of earlier chunks have already gone out (a pipe
// cannot take them back), while with -o FILE nothing is left behind.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "octex/lookup.h"
#include "octex/normal_map.h"
#include "octex/texture_file.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/number_check.h"
#include "octex_cli/point_reader.h"
#include "octex_cli/texture_input.h"

namespace {

constexpr size_t kChunkPoints = size_t(1) << 16;  // points looked up per batch
constexpr size_t kFormatPoints = 4096;            // points formatted per task

void putF32(float v, char* out) {
    uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    for (int i = 0; i < 4; ++i) out[i] = char((u >> (8 * i)) & 0xffu);
}

/// Makes sampled linear values what oct-sample prints: the stored colour space
/// unless `linear`, integer sample types clamped to [0,1] (NaN stays NaN).
void finishValues(const octex::ChannelLayout& layout, bool linear, float* v) {
    if (!linear) octex::toStoredSpace(layout, v);
    if (layout.type == octex::SampleType::U8 || layout.type == octex::SampleType::U16)
        for (int c = 0; c < layout.channels; ++c) {
            if (v[c] < 0.0f) v[c] = 0.0f;
            if (v[c] > 1.0f) v[c] = 1.0f;
        }
}

/// Makes a normal texture's look-up (three biased channels) a unit normal,
/// NaN in every component where it has none (no colour, or (nearly) zero).
void finishNormal(float* v) {
    const std::array<float, 3> n = octex::unbiasNormal(v);
    const bool none = n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f;
    for (size_t c = 0; c < 3; ++c) v[c] = none ? std::nanf("") : n[c];
}

/// Appends `count` values of `channels` each as text lines ("%.6g", "nan").
void formatText(const float* values, size_t count, int channels, std::string& out) {
    const size_t start = out.size();
    out.resize(start + count * size_t(channels) * 16);
    char* p = out.data() + start;
    char* const end = out.data() + out.size();
    for (size_t i = 0; i < count; ++i) {
        for (int c = 0; c < channels; ++c) {
            const float v = values[i * size_t(channels) + size_t(c)];
            if (std::isnan(v)) {
                std::memcpy(p, "nan", 3);
                p += 3;
            } else {
                p = std::to_chars(p, end, v, std::chars_format::general, 6).ptr;
            }
            *p++ = c + 1 < channels ? ' ' : '\n';
        }
    }
    out.resize(size_t(p - out.data()));
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-sample", "Look up an octree texture at points read as 'x y z' lines");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addThreads();
    cmd.addJson();
    std::string texture, points = "-", output = "-", filterName = "smooth";
    double width = 0.0;
    bool linear = false, binary = false;
    octex::cli::TextureInputOptions textureInput;
    CLI::App& app = cmd.app();
    app.add_option("TEXTURE", texture, "texture file (.oct or .octr), '-' for stdin (then --points names a file)")
        ->required();
    app.add_option("--points", points, "points in texture space, 'x y z' per line ('-' = stdin)")
        ->capture_default_str();
    app.add_option("-o,--output", output, "where the values go ('-' = stdout)")->capture_default_str();
    app.add_option("--filter", filterName,
                   "nearest (the leaf), smooth (3x3x3, tri-quadratic B-spline), quartic (5x5x5)")
        ->check(CLI::IsMember({"nearest", "smooth", "quartic"}))
        ->capture_default_str();
    app.add_option("--width", width,
                   "footprint in texture-space units: each value is averaged over a cube about this wide, read "
                   "from the mip values (a .oct gets them computed in memory); 0 = point look-ups")
        ->check(octex::cli::finiteNumber(0.0))
        ->capture_default_str();
    textureInput.addCacheOption(app);
    textureInput.addMaxMemoryOption(app);
    app.add_flag("--linear", linear, "print linear values, not the texture's stored colour space");
    app.add_flag("--binary", binary, "points as float64 little-endian x y z, values as float32 little-endian");
    app.footer(
        "Text points: blank lines and '#' comments are skipped; a malformed line stops the run (exit 1).\n"
        "Values: one line per point, channels (alpha too) as %.6g separated by single spaces,\n"
        "'nan' in every channel where the texture has no colour. A bad line stops the run\n"
        "before the values of its chunk of 65536 points are written (with -o FILE, before\n"
        "anything is: the file appears only when every point was looked up).\n"
        "--width applies to every point (a per-point width column is not supported: a line of\n"
        "four numbers is malformed). --filter is the look-up where minification reaches the leaves.\n"
        "A normal texture (the \"normal\" metadata member, formats/oct/SPEC.md 4.4) prints unit\n"
        "normals: x y z in texture space, the look-up's biased values unbiased and renormalised,\n"
        "'nan' in all three where it has no colour or they average out to nothing (--linear\n"
        "changes nothing; --json says \"values\": \"normal\", else \"stored\" or \"linear\").\n\n" +
        app.get_footer());

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (texture == "-" && points == "-")
            return octex::cli::usageError(
                "the texture and the points cannot both come from stdin: give the points with --points FILE");
        if (!(width >= 0.0)) return octex::cli::usageError("--width: must be a finite number >= 0");  // checked above
        const octex::Filter filter = filterName == "nearest"   ? octex::Filter::Nearest
                                     : filterName == "quartic" ? octex::Filter::Quartic
                                                               : octex::Filter::Smooth;
        octex::TextureOpenOptions open = textureInput.openOptions();
        open.minify = width > 0.0;
        OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<octex::TextureFile> tex,
                               octex::cli::openTexture(ctx, texture, open));
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(points, binary));
        OCTEX_ASSIGN_OR_RETURN(auto out, ctx.openOutput(output, binary));
        const octex::TextureAccess& access = *tex;
        const octex::ChannelLayout layout = access.info().layout;
        const size_t channels = layout.channels;
        OCTEX_ASSIGN_OR_RETURN(const bool normal, octex::cli::isNormalTextureFile(*tex, texture));

        const auto start = std::chrono::steady_clock::now();
        octex::cli::PointReader reader(*in, binary);
        std::vector<double> xyz;
        std::vector<float> values;
        std::vector<std::string> text((kChunkPoints + kFormatPoints - 1) / kFormatPoints);
        std::string bytes;
        uint64_t total = 0;
        for (;;) {
            OCTEX_RETURN_IF_ERROR(reader.next(xyz, kChunkPoints));
            const size_t count = xyz.size() / 3;
            if (count == 0) break;
            values.resize(count * channels);
            octex::BatchOptions batch;
            batch.width = width;
            OCTEX_RETURN_IF_ERROR(octex::sampleBatch(access, xyz.data(), count, filter, values.data(), batch));
            const size_t pieces = (count + kFormatPoints - 1) / kFormatPoints;
            tbb::parallel_for(size_t(0), pieces, [&](size_t piece) {
                const size_t first = piece * kFormatPoints, n = std::min(kFormatPoints, count - first);
                float* v = values.data() + first * channels;
                for (size_t i = 0; i < n; ++i) {
                    if (normal)
                        finishNormal(v + i * channels);
                    else
                        finishValues(layout, linear, v + i * channels);
                }
                if (!binary) {
                    text[piece].clear();
                    formatText(v, n, int(channels), text[piece]);
                }
            });
            if (binary) {
                bytes.resize(values.size() * 4);
                for (size_t i = 0; i < values.size(); ++i) putF32(values[i], bytes.data() + 4 * i);
                OCTEX_RETURN_IF_ERROR(out->write(bytes.data(), bytes.size()));
            } else {
                for (size_t piece = 0; piece < pieces; ++piece)
                    OCTEX_RETURN_IF_ERROR(out->write(text[piece].data(), text[piece].size()));
            }
            total += count;
        }
        OCTEX_RETURN_IF_ERROR(out->commit());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (ctx.json()) {
            octex::cli::Report report;
            report["texture"] = texture;
            report["points"] = total;
            report["filter"] = octex::toString(filter);
            report["width"] = width;
            report["values"] = normal ? "normal" : linear ? "linear" : "stored";
            octex::cli::reportMinification(*tex, report);
            report["seconds"] = seconds;
            octex::cli::printReport(ctx, report);
        } else {
            ctx.info(std::to_string(total) + " points (" + octex::toString(filter) +
                     (width > 0.0 ? ", width " + std::to_string(width) : std::string()) + ") in " +
                     std::to_string(seconds) + " s: " + std::to_string(seconds > 0 ? uint64_t(total / seconds) : 0) +
                     " points/s");
        }
        return octex::Status::ok();
    });
}
