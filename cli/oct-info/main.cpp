// oct-info: a texture file's header, metadata, cells per depth and sizes, as
// stable `key: value` text or JSON; --check verifies it and exits 1 on any fault;
// --compare-2d sizes it against the 2D maps of a glTF model (exit 4 over --max-ratio).
// A render file (.octr, told by its magic) also reports its tiles and bytes per level.
// Both report the nodes not valid for minification, per depth (DESIGN.md §4):
// a .oct's by minifiableNodes with its metadata's "bleed_tolerance", a .octr's
// as its tiles store them (flags bit 7).
#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octex/gltf_read.h"
#include "octex/image_probe.h"
#include "octex/mip.h"
#include "octex/normal_texture.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/scene_read.h"
#include "octex/texture_file.h"
#include "octex/texture_parts.h"
#include "octex/versions.h"
#include "octex_cli/bleed_tolerance.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"
#include "octex_cli/model_flags.h"
#include "octex_cli/number_check.h"
#include "octex_cli/texture_set.h"

namespace {

using octex::cli::Report;

std::string hex64(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016" PRIx64, v);
    return text;
}

double ratio(uint64_t a, uint64_t b) { return b ? double(a) / double(b) : 0.0; }

/// The "parts" member: how texture space differs from the rest pose (texture_parts.h).
octex::Result<Report> partsReport(const std::string& metadata, const std::string& name) {
    octex::Result<octex::TextureParts> parts = octex::partsFromMetadata(metadata);
    if (!parts) return parts.status().withContext(name);
    if (parts->by == octex::PartGrouping::None) return Report("none: texture space is the rest pose");
    Report list = Report::array();
    for (const octex::TexturePart& p : parts->parts) list.push_back({{"name", p.name}, {"translation", p.translation}});
    return Report{{"by", octex::toString(parts->by)}, {"count", parts->parts.size()}, {"list", list}};
}

/// The "minification" member: the nodes not valid for minification, in all
/// and per depth 0..`deepest`.
Report minificationReport(uint64_t invalid, const uint64_t* invalidPerDepth, int deepest) {
    Report perDepth = Report::array();
    for (int d = 0; d <= std::max(deepest, 0); ++d) perDepth.push_back(invalidPerDepth[d]);
    return {{"invalid_nodes", invalid}, {"invalid_per_depth", perDepth}};
}

octex::Result<Report> describe(const std::string& name, const octex::OctFile& f) {
    const octex::OctHeader& h = f.header;
    const octex::OctreeStats s = f.tree.stats();
    Report r;
    r["file"] = name;
    r["format"] = "oct";
    r["version"] = octex::formatVersion(h.versionMajor, h.versionMinor);
    r["header_bytes"] = h.headerSize;
    r["layout"] = {{"channels", h.layout.channels},
                   {"sample_type", octex::toString(h.layout.type)},
                   {"colour_space", octex::toString(h.layout.space)},
                   {"role", octex::toString(h.layout.role)},
                   {"alpha", h.layout.hasAlpha}};
    r["max_depth"] = h.maxDepth;
    r["encoding"] = h.encoding == octex::OctBodyEncoding::Zstd ? "zstd" : "raw";
    r["root"] = {{"origin", h.root.origin}, {"edge", h.root.edge}};
    r["nodes"] = s.nodes;
    r["leaves"] = s.leaves;
    r["held_values"] = s.heldValues;
    r["mip_values"] = s.mipValues;
    r["deepest_leaf"] = s.deepestLeaf;
    Report levels = Report::array();
    for (int d = 0; d <= std::max(s.deepestLeaf, 0); ++d)
        levels.push_back({{"nodes", s.nodesPerDepth[size_t(d)]}, {"leaves", s.leavesPerDepth[size_t(d)]}});
    r["levels"] = levels;
    r["bytes"] = {{"on_disk", f.fileBytes}, {"in_memory", s.memoryBytes}, {"metadata", h.metadataBytes}};
    r["bytes_per_leaf"] = {{"on_disk", ratio(f.fileBytes, s.leaves)}, {"in_memory", ratio(s.memoryBytes, s.leaves)}};
    r["nodes_per_leaf"] = ratio(s.nodes, s.leaves);
    r["checksum"] = "xxh3-64:" + hex64(f.checksum);
    if (s.mipValues == 0) {
        r["minification"] = "no mip values";
    } else {
        OCTEX_ASSIGN_OR_RETURN(const double tolerance, octex::bleedToleranceOf(f.metadata, name));
        const octex::Minifiability m = octex::minifiableNodes(f.tree, tolerance);
        r["minification"] = minificationReport(m.invalid, m.invalidPerDepth.data(), s.deepestLeaf);
        r["minification"]["bleed_tolerance"] = octex::cli::bleedToleranceValue(tolerance);
    }
    OCTEX_ASSIGN_OR_RETURN(r["parts"], partsReport(f.metadata, name));
    r["metadata"] = Report::parse(f.metadata, nullptr, false);
    return r;
}

/// Up to n bytes from the start of `in`.
octex::Result<std::vector<uint8_t>> readHead(octex::InputStream& in, size_t n) {
    std::vector<uint8_t> bytes(n);
    OCTEX_ASSIGN_OR_RETURN(const size_t got, octex::readUpTo(in, bytes.data(), n));
    bytes.resize(got);
    return bytes;
}

Report layoutReport(const octex::ChannelLayout& l) {
    return {{"channels", l.channels},
            {"sample_type", octex::toString(l.type)},
            {"colour_space", octex::toString(l.space)},
            {"role", octex::toString(l.role)},
            {"alpha", l.hasAlpha}};
}

/// The report of a render file; reads every tile (so any corrupt tile is an error).
octex::Result<Report> describeOctr(const octex::OctrFile& f) {
    const octex::OctrHeader& h = f.header();
    const uint64_t bpv = h.layout.bytesPerValue();
    struct Level {
        uint64_t nodes = 0, leaves = 0, held = 0;
    };
    std::vector<uint64_t> invalidPerDepth(size_t(h.maxDepth) + 1);
    uint64_t invalid = 0;
    std::vector<Level> levels(size_t(h.maxDepth) + 1);
    uint64_t minStored = UINT64_MAX, maxStored = 0, storedTotal = 0, decodedTotal = 0, zstdTiles = 0;
    for (uint32_t t = 0; t < h.tileCount; ++t) {
        OCTEX_ASSIGN_OR_RETURN(const octex::OctrTileInfo info, f.tileInfo(t));
        for (size_t l = 0; l < info.nodesPerLevel.size(); ++l) {
            const size_t d = size_t(info.rootDepth) + l;
            levels[d].nodes += info.nodesPerLevel[l];
            levels[d].held += info.heldPerLevel[l];
            invalidPerDepth[d] += info.invalidPerLevel[l];
            invalid += info.invalidPerLevel[l];
            levels[d + 1].leaves += info.leavesPerLevel[l];
        }
        const octex::OctrTileEntry& e = f.tiles()[t];
        minStored = std::min<uint64_t>(minStored, e.storedBytes);
        maxStored = std::max<uint64_t>(maxStored, e.storedBytes);
        storedTotal += e.storedBytes;
        decodedTotal += e.decodedBytes;
        zstdTiles += e.encoding == octex::OctrTileEncoding::Zstd ? 1 : 0;
    }
    int deepest = -1;
    for (int d = 0; d <= h.maxDepth; ++d)
        if (levels[size_t(d)].leaves > 0) deepest = d;
    Report r;
    r["file"] = f.name();
    r["format"] = "octr";
    r["version"] = octex::formatVersion(h.versionMajor, h.versionMinor);
    r["header_bytes"] = h.headerSize;
    r["layout"] = layoutReport(h.layout);
    r["max_depth"] = h.maxDepth;
    r["tile_depth"] = h.tileDepth;
    r["leaf_depth"] = h.leafDepth;
    r["colour_depth"] = h.colourDepth;  // 0: not said (a file before 2.1) or colour from the root
    r["encoding"] = zstdTiles == 0 ? "raw" : zstdTiles == h.tileCount ? "zstd" : "mixed";
    r["root"] = {{"origin", h.root.origin}, {"edge", h.root.edge}};
    r["nodes"] = h.nodeCount;
    r["leaves"] = h.leafCount;
    r["held_values"] = h.heldCount;
    r["mip_values"] = h.mipCount;
    r["deepest_leaf"] = deepest;
    r["tiles"] = {{"count", h.tileCount},
                  {"zstd", zstdTiles},
                  {"stored_bytes", {{"min", minStored}, {"mean", ratio(storedTotal, h.tileCount)}, {"max", maxStored}}},
                  {"decoded_bytes", decodedTotal}};
    // Per depth: the nodes (masks and flags, mip value, held values) and the leaf values there.
    Report levelReport = Report::array();
    for (int d = 0; d <= std::max(deepest, 0); ++d) {
        const Level& l = levels[size_t(d)];
        levelReport.push_back({{"nodes", l.nodes},
                               {"leaves", l.leaves},
                               {"bytes", l.nodes * (3 + bpv) + (l.held + l.leaves) * bpv}});
    }
    r["levels"] = levelReport;
    const uint64_t directory = h.tilesOffset;
    r["bytes"] = {{"on_disk", f.fileBytes()},
                  {"directory", directory},
                  {"index", h.tilesOffset - h.indexOffset},
                  {"tiles", storedTotal},
                  {"metadata", h.metadataBytes}};
    r["bytes_per_leaf"] = {{"on_disk", ratio(f.fileBytes(), h.leafCount)},
                           {"decoded", ratio(decodedTotal, h.leafCount)}};
    r["nodes_per_leaf"] = ratio(h.nodeCount, h.leafCount);
    r["checksum"] = "xxh3-64:" + hex64(f.checksum());
    r["minification"] = minificationReport(invalid, invalidPerDepth.data(), deepest);
    // octr SPEC §7.3: a 1.x file stores no validity; the reader derives it from the normal flags.
    r["minification"]["validity"] = h.versionMajor == 1 ? "derived from the normal flags" : "stored";
    OCTEX_ASSIGN_OR_RETURN(r["parts"], partsReport(f.metadata(), f.name()));
    r["metadata"] = Report::parse(f.metadata(), nullptr, false);
    return r;
}

// The map roles --map accepts, by the names toString(Role) gives.
const std::map<std::string, octex::GltfMapRole> kMapRoles = {
    {"baseColor", octex::GltfMapRole::BaseColor},
    {"emissive", octex::GltfMapRole::Emissive},
    {"metallicRoughness", octex::GltfMapRole::MetallicRoughness},
    {"occlusion", octex::GltfMapRole::Occlusion},
    {"normal", octex::GltfMapRole::Normal},
};

/// The role of a texture's maps: "normal" for a normal texture (its metadata
/// says so), else its layout's role name.
octex::Result<std::string> roleOf(const octex::OctFile& f) {
    OCTEX_ASSIGN_OR_RETURN(const bool normal, octex::isNormalTexture(f.metadata, f.header.layout));
    return std::string(normal ? "normal" : octex::toString(f.header.layout.role));
}

/// One texture of a --compare-2d: the file and the role of the maps it replaced.
struct Compared {
    const octex::OctFile* file;
    std::string role;
    std::string name;  ///< the file's name as given
};

std::string baseName(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The "compare_2d" member: the octree textures' bytes beside the distinct
/// images the model's primitives use for their roles (deduplicated by resolved
/// path, or by image index for embedded images, across the roles too), and
/// the ratios octree / 2D. One texture: "map" names its role. A set
/// (uv2oct --map all): "maps" names the roles, "textures" lists each file and
/// every image the roles that use it.
octex::Result<Report> compare2d(const std::vector<Compared>& textures, const std::string& modelPath,
                                const octex::GltfLoadOptions& loadOptions) {
    const bool set = textures.size() > 1;
    OCTEX_ASSIGN_OR_RETURN(octex::GltfScene scene, octex::loadScene(modelPath, loadOptions));

    // The materials the scene's primitives use, in first-use order; a model
    // whose primitives use none falls back to every material of the file.
    std::vector<int> materials;
    for (const octex::GltfPrimitive& p : scene.primitives)
        if (p.material >= 0 && size_t(p.material) < scene.materials.size() &&
            std::find(materials.begin(), materials.end(), p.material) == materials.end())
            materials.push_back(p.material);
    if (materials.empty())
        for (size_t m = 0; m < scene.materials.size(); ++m) materials.push_back(int(m));

    Report images = Report::array();
    std::vector<std::string> seen;
    uint64_t diskTotal = 0, rawTotal = 0;
    for (const Compared& t : textures) {
        bool any = false;
        for (const int m : materials) {
            const octex::GltfTextureRef* ref = scene.materials[size_t(m)].map(kMapRoles.at(t.role));
            if (!ref) continue;
            any = true;
            const bool embedded = ref->imagePath.empty();
            const std::string key = embedded ? "#" + std::to_string(ref->image) : ref->imagePath;
            if (const auto at = std::find(seen.begin(), seen.end(), key); at != seen.end()) {
                Report& maps = images[size_t(at - seen.begin())]["maps"];
                if (set && std::find(maps.begin(), maps.end(), t.role) == maps.end()) maps.push_back(t.role);
                continue;
            }
            seen.push_back(key);
            const std::string name =
                embedded ? "image " + std::to_string(ref->image) + " (embedded)" : baseName(ref->imagePath);
            auto probe = embedded ? octex::probeImage(ref->encodedBytes, modelPath + ": " + name, ref->mimeType)
                                  : octex::probeImage(ref->imagePath);
            if (!probe) {
                // A missing or unreadable map is the model's fault, not the system's.
                const octex::Status s = probe.status();
                return octex::Status(s.code() == octex::Errc::Io ? octex::Errc::InvalidData : s.code(),
                                     embedded ? s.message()
                                              : modelPath + ": material " + std::to_string(m) + ": " + s.message());
            }
            diskTotal += probe->bytesOnDisk;
            rawTotal += probe->rawBytes();
            images.push_back({{"name", name},
                              {"image", ref->image},
                              {"width", probe->width},
                              {"height", probe->height},
                              {"channels", probe->channels},
                              {"bits_per_channel", probe->bitsPerChannel},
                              {"on_disk", probe->bytesOnDisk},
                              {"raw", probe->rawBytes()}});
            if (set) images.back()["maps"] = Report::array({t.role});
        }
        if (!any) return octex::invalidData(modelPath + ": no material has a map for role '" + t.role + "'");
    }

    uint64_t octDisk = 0, octRaw = 0;
    Report files = Report::array();
    for (const Compared& t : textures) {
        const octex::OctreeStats s = t.file->tree.stats();
        const uint64_t raw = (s.leaves + s.heldValues + s.mipValues) * t.file->header.layout.bytesPerValue();
        octDisk += t.file->fileBytes;
        octRaw += raw;
        files.push_back({{"map", t.role}, {"file", t.name}, {"on_disk", t.file->fileBytes}, {"raw", raw}});
    }

    Report r;
    r["model"] = modelPath;
    if (set) {
        Report roles = Report::array();
        for (const Compared& t : textures) roles.push_back(t.role);
        r["maps"] = roles;
        r["textures"] = files;
    } else {
        r["map"] = textures[0].role;
    }
    r["images"] = images;
    r["maps_2d"] = {{"count", images.size()}, {"on_disk", diskTotal}, {"raw", rawTotal}};
    r["octree"] = {{"on_disk", octDisk}, {"raw", octRaw}};
    r["ratio"] = {{"on_disk", ratio(octDisk, diskTotal)}, {"raw", ratio(octRaw, rawTotal)}};
    return r;
}

/// --max-ratio: fails the gate (exit 4) when the compared octree is over `maxRatio` times the 2D maps on disk.
octex::Status gateRatio(octex::cli::Context& ctx, const Report& report, bool given, double maxRatio) {
    if (!given) return octex::Status::ok();
    const double onDisk = report["compare_2d"]["ratio"]["on_disk"].get<double>();
    if (onDisk > maxRatio) {
        char text[160];
        std::snprintf(text, sizeof text, "octree texture is %.3g\u00d7 its 2D maps on disk, over --max-ratio %g",
                      onDisk, maxRatio);
        ctx.failGate(text);
    }
    return octex::Status::ok();
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-info", "Print a texture file's header, metadata, cells per depth and sizes");
    cmd.setFormats({octex::TextureFormat::Oct, octex::TextureFormat::Octr});
    cmd.addJson();
    std::string input;
    bool check = false;
    uint64_t maxMemoryMb = 16384;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input,
                   "texture file (.oct or .octr), '-' for stdin; with --compare-2d also a set, OUT.{role}.oct "
                   "(uv2oct --map all): every file of it that exists, against all the maps it replaced")
        ->required();
    app.add_flag("--check", check, "verify structure and checksums (every tile of a .octr); exit 1 on any fault");
    app.add_option("--max-memory-mb", maxMemoryMb,
                   "refuse a .oct tree, or a .octr (read whole), larger than this in memory")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 30))
        ->capture_default_str();
    std::string model, mapRole;
    double maxRatio = 0.0;
    CLI::Option* compareOpt =
        app.add_option("--compare-2d", model, "size the texture against this glTF model's 2D maps");
    std::vector<std::string> roleNames;
    for (const auto& entry : kMapRoles) roleNames.push_back(entry.first);
    app.add_option("--map", mapRole, "the maps to compare with (default: the texture's role)")
        ->check(CLI::IsMember(roleNames))
        ->needs(compareOpt);
    CLI::Option* maxRatioOpt =
        app.add_option("--max-ratio", maxRatio, "exit 4 when the octree is over R (>= 0) times the 2D maps on disk")
            ->check(octex::cli::finiteNumber(0.0))
            ->needs(compareOpt);
    octex::cli::ModelFlags modelFlags;
    modelFlags.add(app, compareOpt);

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        if (!model.empty() && octex::cli::isTextureSet(input)) {
            // A set: each role's file that exists, read and checked, against all the maps.
            if (!mapRole.empty()) return octex::cli::usageError("--map names one role; a set names its files");
            std::vector<octex::OctFile> files;
            std::vector<std::string> names, roles;
            for (const auto& [role, unused] : kMapRoles) {
                const std::string path = octex::cli::textureOfRole(input, role);
                if (!std::filesystem::exists(path)) continue;
                OCTEX_ASSIGN_OR_RETURN(auto setIn, ctx.openInput(path));
                octex::OctReadOptions options;
                options.limits.maxMemoryBytes = size_t(maxMemoryMb) << 20;
                auto file = octex::readOct(*setIn, options);
                if (!file) return file.status().withContext(setIn->name());
                OCTEX_ASSIGN_OR_RETURN(const std::string fileRole, roleOf(*file));
                if (fileRole != role)
                    return octex::invalidData(setIn->name() + ": holds a " + fileRole + " texture, not " + role);
                files.push_back(std::move(file).value());
                names.push_back(setIn->name());
                roles.push_back(role);
            }
            if (files.empty()) return octex::Status(octex::Errc::Io, input + ": no file of the set exists");
            std::vector<Compared> textures;
            for (size_t t = 0; t < files.size(); ++t) textures.push_back({&files[t], roles[t], names[t]});
            Report report;
            report["set"] = input;
            if (check) report["check"] = "ok";
            OCTEX_ASSIGN_OR_RETURN(report["compare_2d"], compare2d(textures, model, modelFlags.loadOptions()));
            octex::cli::printReport(ctx, report, {});
            return gateRatio(ctx, report, bool(*maxRatioOpt), maxRatio);
        }
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));
        OCTEX_ASSIGN_OR_RETURN(std::vector<uint8_t> head, readHead(*in, 8));
        if (octex::textureFormatOfMagic(head.data(), head.size()) == octex::TextureFormat::Octr) {
            if (!model.empty()) return octex::cli::usageError("--compare-2d reads .oct files; unpack the .octr first");
            // oct-info reads every tile anyway: the whole file, from the stream already open.
            octex::PrefixedInputStream whole(std::move(head), *in);
            octex::OctrReadOptions octrOptions;
            octrOptions.maxStreamBytes = maxMemoryMb << 20;
            OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<octex::OctrFile> octr,
                                   octex::OctrFile::read(whole, octrOptions));
            OCTEX_ASSIGN_OR_RETURN(Report report, describeOctr(*octr));
            if (check) {
                OCTEX_RETURN_IF_ERROR(octr->verifyAllTiles());
                report["check"] = "ok";
            }
            octex::cli::printReport(ctx, report, {"metadata"});
            return octex::Status::ok();
        }
        octex::PrefixedInputStream stream(std::move(head), *in);
        octex::OctReadOptions options;
        options.limits.maxMemoryBytes = size_t(maxMemoryMb) << 20;
        auto file = octex::readOct(stream, options);
        if (!file) return file.status().withContext(in->name());
        OCTEX_ASSIGN_OR_RETURN(Report report, describe(in->name(), *file));
        if (check) report["check"] = "ok";
        if (!model.empty()) {
            std::string role = mapRole;
            if (role.empty()) {
                OCTEX_ASSIGN_OR_RETURN(role, roleOf(*file));
                if (kMapRoles.find(role) == kMapRoles.end())
                    return octex::cli::usageError(in->name() + ": the texture's role is '" + role +
                                                  "'; name the maps to compare with --map");
            }
            OCTEX_ASSIGN_OR_RETURN(report["compare_2d"],
                                   compare2d({{&*file, role, in->name()}}, model, modelFlags.loadOptions()));
        }
        octex::cli::printReport(ctx, report, {"metadata"});
        return gateRatio(ctx, report, bool(*maxRatioOpt), maxRatio);
    });
}
