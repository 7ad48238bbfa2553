// A tool's .oct output: --compress, then write and commit.
#include "octex_cli/texture_output.h"

namespace octex::cli {

void TextureOutputOptions::addCompressOption(CLI::App& app, const std::string& help) {
    app.add_flag("--compress", compress, help);
}

OctWriteOptions TextureOutputOptions::octOptions() const {
    OctWriteOptions options;
    if (compress) options.encoding = OctBodyEncoding::Zstd;
    return options;
}

Result<uint64_t> writeOctTexture(AtomicOutput& out, const Octree& tree, const std::string& metadata,
                                 const TextureOutputOptions& options) {
    OCTEX_RETURN_IF_ERROR(writeOct(out, tree, metadata, options.octOptions()).withContext(out.name()));
    const uint64_t bytes = out.bytesWritten();
    OCTEX_RETURN_IF_ERROR(out.commit());
    return bytes;
}

}  // namespace octex::cli
