// oct-info: a texture file's header, metadata, cells per depth and sizes, as
// stable `key: value` text or JSON; --check verifies it and exits 1 on any fault.
#include <cinttypes>
#include <cstdio>
#include <string>

#include "octex/oct_file.h"
#include "octex_cli/command.h"
#include "octex_cli/json_report.h"

namespace {

using octex::cli::Report;

std::string hex64(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016" PRIx64, v);
    return text;
}

double ratio(uint64_t a, uint64_t b) { return b ? double(a) / double(b) : 0.0; }

Report describe(const std::string& name, const octex::OctFile& f) {
    const octex::OctHeader& h = f.header;
    const octex::OctreeStats s = f.tree.stats();
    Report r;
    r["file"] = name;
    r["format"] = "oct";
    r["version"] = std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor);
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
    r["bytes_per_leaf"] = {{"on_disk", ratio(f.fileBytes, s.leaves)},
                           {"in_memory", ratio(s.memoryBytes, s.leaves)}};
    r["nodes_per_leaf"] = ratio(s.nodes, s.leaves);
    r["checksum"] = "xxh3-64:" + hex64(f.checksum);
    r["metadata"] = Report::parse(f.metadata, nullptr, false);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    octex::cli::Command cmd("oct-info", "Print a texture file's header, metadata, cells per depth and sizes");
    cmd.setFormatVersions("oct " + std::to_string(octex::kOctVersionMajor) + "." +
                          std::to_string(octex::kOctVersionMinor));
    cmd.addJson();
    std::string input;
    bool check = false;
    uint64_t maxMemoryMb = 16384;
    CLI::App& app = cmd.app();
    app.add_option("INPUT", input, "texture file (.oct), '-' for stdin")->required();
    app.add_flag("--check", check, "verify structure and checksum; exit 1 on any fault");
    app.add_option("--max-memory-mb", maxMemoryMb, "refuse a tree larger than this in memory")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 30))
        ->capture_default_str();

    return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
        OCTEX_ASSIGN_OR_RETURN(auto in, ctx.openInput(input));
        octex::OctReadOptions options;
        options.limits.maxMemoryBytes = size_t(maxMemoryMb) << 20;
        auto file = octex::readOct(*in, options);
        if (!file) return file.status().withContext(in->name());
        Report report = describe(in->name(), *file);
        if (check) report["check"] = "ok";
        octex::cli::printReport(ctx, report, {"metadata"});
        return octex::Status::ok();
    });
}
