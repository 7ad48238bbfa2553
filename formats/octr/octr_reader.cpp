// OctrFile: opening (mapped or owned bytes), the tile cache and look-up sessions.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "octr_file_impl.h"

namespace octex {

OctrFile::Impl::~Impl() {
    if (mapped) ::munmap(mapped, mappedBytes);
}

octr::TileShape OctrFile::Impl::shape(uint32_t tile) const {
    octr::TileShape s;
    s.top = tile == 0;
    s.rootDepth = tile == 0 ? 0 : header.tileDepth;
    s.tileDepth = header.tileDepth;
    s.maxDepth = header.maxDepth;
    s.bytesPerValue = header.layout.bytesPerValue();
    s.links = header.tileCount - 1;
    s.leafDepth = header.leafDepth;
    s.heldValues = header.heldCount > 0;
    s.maxTileBytes = options.maxTileBytes;
    return s;
}

Result<std::shared_ptr<const octr::DecodedTile>> OctrFile::Impl::decode(uint32_t tile) const {
    const OctrTileEntry& e = tiles[tile];
    auto decoded = octr::decodeTile(data + e.offset, e, shape(tile));
    if (!decoded) return decoded.status().withContext("tile " + std::to_string(tile));
    return decoded;
}

Result<std::shared_ptr<const octr::DecodedTile>> OctrFile::Impl::load(uint32_t tile) const {
    {
        std::lock_guard<std::mutex> lock(mutex);
        const auto found = cache.find(tile);
        if (found != cache.end()) {
            lru.splice(lru.begin(), lru, found->second.lru);
            ++stats.hits;
            return found->second.tile;
        }
    }
    // Decoded outside the lock, so other threads' look-ups go on; two threads
    // missing the same tile both decode it, and the first to insert wins.
    OCTEX_ASSIGN_OR_RETURN(std::shared_ptr<const octr::DecodedTile> decoded, decode(tile));
    std::lock_guard<std::mutex> lock(mutex);
    const auto found = cache.find(tile);
    if (found != cache.end()) {
        lru.splice(lru.begin(), lru, found->second.lru);
        return found->second.tile;
    }
    lru.push_front(tile);
    cache.emplace(tile, CacheEntry{decoded, lru.begin()});
    ++stats.tilesLoaded;
    ++stats.residentTiles;
    stats.residentBytes += decoded->memoryBytes();
    while (stats.residentBytes > options.cacheBytes && lru.size() > 1) {
        const auto victim = cache.find(lru.back());
        stats.residentBytes -= victim->second.tile->memoryBytes();
        --stats.residentTiles;
        ++stats.evictions;
        cache.erase(victim);
        lru.pop_back();
    }
    return decoded;
}

namespace {

/// A Sampler's view: tile 0, and every tile it was given since release()
/// (the Sampler bounds them through heldBlocks()).
class OctrSession final : public NodeSession {
public:
    explicit OctrSession(const OctrFile::Impl& file) : m_file(file) {}

    const NodeBlock& top() override { return m_file.top->block; }

    Result<const NodeBlock*> linked(uint32_t link) override {
        if (link >= m_file.header.tileCount - 1)  // tile 0's check makes this unreachable from a look-up
            return invalidData(m_file.name + ": link " + std::to_string(link) + " names no tile");
        const uint32_t tile = link + 1;
        if (m_last && m_lastNumber == tile) return &m_last->block;
        const auto found = m_pins.find(tile);
        if (found != m_pins.end()) {
            m_last = found->second.get();
        } else {
            auto loaded = m_file.load(tile);
            if (!loaded) return loaded.status().withContext(m_file.name);
            m_last = loaded->get();
            m_pins.emplace(tile, std::move(loaded).value());
        }
        m_lastNumber = tile;
        return &m_last->block;
    }

    size_t heldBlocks() const override { return m_pins.size(); }

    void release() override {
        m_pins.clear();
        m_last = nullptr;
    }

private:
    const OctrFile::Impl& m_file;
    std::unordered_map<uint32_t, std::shared_ptr<const octr::DecodedTile>> m_pins;
    const octr::DecodedTile* m_last = nullptr;  // the tile linked() returned last
    uint32_t m_lastNumber = 0;
};

}  // namespace

OctrFile::OctrFile(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
OctrFile::~OctrFile() = default;

Result<std::unique_ptr<OctrFile>> OctrFile::open(const std::string& path, const OctrReadOptions& options) {
    auto impl = std::make_unique<Impl>();
    impl->name = path;
    impl->options = options;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return ioError(path + ": " + std::strerror(errno));
    struct stat st;
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        return ioError(path + ": " + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode)) {
        ::close(fd);
        return ioError(path + ": is a directory");
    }
    if (!S_ISREG(st.st_mode)) {  // a pipe or a device: read it whole
        for (;;) {
            const size_t at = impl->owned.size();
            impl->owned.resize(at + (size_t(1) << 20));
            const ssize_t n = ::read(fd, impl->owned.data() + at, impl->owned.size() - at);
            if (n < 0 && errno == EINTR) {
                impl->owned.resize(at);
                continue;
            }
            if (n < 0) {
                const int err = errno;
                ::close(fd);
                return ioError(path + ": read failed: " + std::strerror(err));
            }
            impl->owned.resize(at + size_t(n));
            if (n == 0) break;
        }
        ::close(fd);
        impl->data = impl->owned.data();
        impl->size = impl->owned.size();
    } else if (st.st_size > 0) {
        void* map = ::mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
        const int err = errno;
        ::close(fd);
        if (map == MAP_FAILED) return ioError(path + ": cannot map the file: " + std::strerror(err));
        impl->mapped = map;
        impl->mappedBytes = size_t(st.st_size);
        impl->data = static_cast<const uint8_t*>(map);
        impl->size = size_t(st.st_size);
    } else {
        ::close(fd);
    }
    OCTEX_RETURN_IF_ERROR(openOctrDirectory(*impl).withContext(path));
    return std::unique_ptr<OctrFile>(new OctrFile(std::move(impl)));
}

Result<std::unique_ptr<OctrFile>> OctrFile::fromBytes(std::vector<uint8_t> bytes, const std::string& name,
                                                      const OctrReadOptions& options) {
    auto impl = std::make_unique<Impl>();
    impl->name = name;
    impl->options = options;
    impl->owned = std::move(bytes);
    impl->data = impl->owned.data();
    impl->size = impl->owned.size();
    OCTEX_RETURN_IF_ERROR(openOctrDirectory(*impl).withContext(name));
    return std::unique_ptr<OctrFile>(new OctrFile(std::move(impl)));
}

const TextureInfo& OctrFile::info() const { return m_impl->info; }
std::unique_ptr<NodeSession> OctrFile::newSession() const { return std::make_unique<OctrSession>(*m_impl); }
const std::string& OctrFile::name() const { return m_impl->name; }
const OctrHeader& OctrFile::header() const { return m_impl->header; }
const std::string& OctrFile::metadata() const { return m_impl->metadata; }
const std::vector<OctrTileEntry>& OctrFile::tiles() const { return m_impl->tiles; }
uint64_t OctrFile::fileBytes() const { return m_impl->size; }
uint64_t OctrFile::checksum() const { return m_impl->checksum; }

OctrCacheStats OctrFile::cacheStats() const {
    std::lock_guard<std::mutex> lock(m_impl->mutex);
    return m_impl->stats;
}

}  // namespace octex
