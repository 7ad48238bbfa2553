// The fuzz targets' entry functions (fuzz_entries.h).
#include "fuzz_entries.h"

#include <stdlib.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "octex/camera_file.h"
#include "octex/lookup.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/scene_read.h"
#include "octex/stream.h"
#include "octex_cli/point_reader.h"

namespace octex::fuzz {

namespace {

constexpr size_t kTreeBytes = size_t(64) << 20;  // a tree read may grow to this
constexpr uint32_t kMetadataBytes = 1u << 20;    // the metadata block read
constexpr uint32_t kTileBytes = 16u << 20;       // one decoded .octr tile
constexpr size_t kCacheBytes = size_t(4) << 20;  // the .octr tile cache
constexpr uint32_t kMaxTilesDecoded = 4096;      // tiles decoded one by one (tileInfo)
constexpr size_t kPointsPerChunk = 7;            // points asked of the PointReader at a time
constexpr size_t kPointBytesPerRead = 13;        // bytes it reads at a time: lines and points span reads

/// Look-ups over the texture's root cube: every filter, and minified at two
/// widths, at points inside, on the far faces and outside. Errors (a tile
/// that does not verify) are expected; the values are not checked.
void lookUps(const TextureAccess& texture) {
    Sampler sampler(texture);
    const RootCube& root = texture.info().root;
    constexpr std::array<double, 5> kFractions{{-0.25, 0.1, 0.5, 0.77, 1.0}};
    std::array<float, 16> out{};
    for (const double fx : kFractions)
        for (const double fy : kFractions)
            for (const double fz : {0.3, 0.5, 1.0}) {
                const std::array<double, 3> p{{root.origin[0] + fx * root.edge, root.origin[1] + fy * root.edge,
                                               root.origin[2] + fz * root.edge}};
                for (const Filter filter : {Filter::Nearest, Filter::Smooth, Filter::Quartic})
                    (void)sampler.sample(p, filter, out.data());
                (void)sampler.sample(p, root.edge / 3.0, Filter::Smooth, out.data());
                (void)sampler.sample(p, root.edge / 64.0, Filter::Smooth, out.data());
            }
}

/// A folder of this process's own under the temporary folder, removed at exit.
class ScratchFolder {
public:
    ScratchFolder() {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/octex_fuzz_XXXXXX";
        if (::mkdtemp(pattern.data())) m_path = pattern;
    }
    ~ScratchFolder() {
        std::error_code ec;
        if (!m_path.empty()) std::filesystem::remove_all(m_path, ec);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;

    /// Empty when the folder could not be made.
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

bool looksLikeGltf(const uint8_t* data, size_t size) {
    if (size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F') return true;
    for (size_t i = 0; i < size; ++i) {
        const uint8_t c = data[i];
        if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return c == '{';
    }
    return false;
}

bool writeFile(const std::string& path, const uint8_t* data, size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool written = std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && written;
}

void readPoints(const uint8_t* data, size_t size, bool binary) {
    MemoryInputStream in(data, size, "<fuzz points>");
    cli::PointReader reader(in, binary, kPointBytesPerRead);
    std::vector<double> xyz;
    do {
        if (!reader.next(xyz, kPointsPerChunk)) return;
    } while (!xyz.empty());
}

}  // namespace

std::string readOctBytes(const uint8_t* data, size_t size) {
    MemoryInputStream in(data, size, "<fuzz>.oct");
    OctReadOptions options;
    options.limits.maxMemoryBytes = kTreeBytes;
    options.maxMetadataBytes = kMetadataBytes;
    const Result<OctFile> file = readOct(in, options);
    if (!file) return {};
    lookUps(OctreeAccess(file->tree));
    return {};
}

std::string readOctrBytes(const uint8_t* data, size_t size) {
    OctrReadOptions options;
    options.cacheBytes = kCacheBytes;
    options.maxTileBytes = kTileBytes;
    options.maxMetadataBytes = kMetadataBytes;
    Result<std::unique_ptr<OctrFile>> file =
        OctrFile::fromBytes(std::vector<uint8_t>(data, data + size), "<fuzz>.octr", options);
    if (!file) return {};
    const OctrFile& octr = **file;
    for (uint32_t tile = 0; tile < octr.header().tileCount && tile < kMaxTilesDecoded; ++tile)
        (void)octr.tileInfo(tile);
    (void)octr.verifyAllTiles();
    lookUps(octr);
    OctreeLimits limits;
    limits.maxMemoryBytes = kTreeBytes;
    (void)octr.toOctree(limits);
    return {};
}

std::string loadModelBytes(const uint8_t* data, size_t size) {
    static const ScratchFolder folder;
    if (folder.path().empty()) return "cannot make a temporary folder";
    const std::string gltf = folder.path() + "/model.gltf", obj = folder.path() + "/model.obj";
    std::remove(gltf.c_str());
    std::remove(obj.c_str());
    const std::string& path = looksLikeGltf(data, size) ? gltf : obj;
    if (!writeFile(path, data, size)) return "cannot write " + path;
    GltfLoadOptions posed;
    posed.poseSeconds = 0.5;
    if (!loadScene(path, posed)) return {};
    GltfLoadOptions subdivided;
    subdivided.subdivision.scheme = SubdivisionScheme::CatmullClark;
    subdivided.subdivision.level = 1;
    subdivided.subdivision.limit = true;
    (void)loadScene(path, subdivided);
    return {};
}

std::string parseCameraBytes(const uint8_t* data, size_t size) {
    const Result<Camera> camera = parseCamera(std::string(reinterpret_cast<const char*>(data), size), "<fuzz>");
    if (!camera) return {};
    const std::string json = cameraJson(*camera);
    const Result<Camera> again = parseCamera(json, "<canonical>");
    if (!again) return "the canonical JSON of an accepted camera is refused: " + again.status().message();
    if (cameraJson(*again) != json) return "the canonical JSON of an accepted camera reads back different:\n" + json;
    return {};
}

std::string readPointBytes(const uint8_t* data, size_t size) {
    readPoints(data, size, false);
    readPoints(data, size, true);
    return {};
}

const std::vector<FuzzTarget>& fuzzTargets() {
    static const std::vector<FuzzTarget> targets{{"oct_reader", readOctBytes},
                                                 {"octr_reader", readOctrBytes},
                                                 {"model_loader", loadModelBytes},
                                                 {"camera_reader", parseCameraBytes},
                                                 {"point_reader", readPointBytes}};
    return targets;
}

}  // namespace octex::fuzz
