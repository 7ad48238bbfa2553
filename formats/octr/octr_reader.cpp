// OctrFile: opening (a file read by tiles, or a stream read whole), the tile cache and look-up sessions.
#include <cstring>

#include "../io/little_endian.h"
#include "octr_file_impl.h"
#include "octr_wire.h"

namespace octex {

Status OctrFile::Impl::readAt(uint64_t offset, size_t n, uint8_t* out) const {
    if (!file) {
        if (offset > owned.size() || n > owned.size() - offset)
            return ioError("cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(offset) +
                           ": past the end of the bytes");
        if (n) std::memcpy(out, owned.data() + offset, n);
        return Status::ok();
    }
    auto got = file->readAt(offset, out, n);
    if (!got)
        return ioError("cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(offset) + ": " +
                       got.status().message());
    if (*got < n)
        return ioError("cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(offset) +
                       ": the file now ends at byte " + std::to_string(offset + *got) + " (it was " +
                       std::to_string(size) + " bytes when opened: truncated or replaced while open)");
    return Status::ok();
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
    s.derivesValidity = header.versionMajor == 1;
    s.maxTileBytes = options.maxTileBytes;
    return s;
}

Result<std::shared_ptr<const octr::DecodedTile>> OctrFile::Impl::decode(uint32_t tile) const {
    const OctrTileEntry& e = tiles[tile];
    const std::string what = "tile " + std::to_string(tile);
    // storedBytes is bounded by the file's size (the index was checked against it).
    std::vector<uint8_t> stored(e.storedBytes);
    OCTEX_RETURN_IF_ERROR(readAt(e.offset, stored.size(), stored.data()).withContext(what));
    auto decoded = octr::decodeTile(std::move(stored), e, shape(tile));
    if (!decoded) return decoded.status().withContext(what);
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
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<InputFile> file, InputFile::open(path));
    return open(std::move(file), options);
}

Result<std::unique_ptr<OctrFile>> OctrFile::open(std::unique_ptr<InputFile> file, const OctrReadOptions& options) {
    if (!file->isRegular()) return read(*file, options);  // a pipe or a device: read it whole (SPEC §9)
    auto impl = std::make_unique<Impl>();
    impl->name = file->name();
    impl->options = options;
    impl->size = file->size();
    impl->file = std::move(file);
    OCTEX_RETURN_IF_ERROR(openOctrDirectory(*impl).withContext(impl->name));
    return std::unique_ptr<OctrFile>(new OctrFile(std::move(impl)));
}

Result<std::unique_ptr<OctrFile>> OctrFile::read(InputStream& in, const OctrReadOptions& options) {
    const std::string& name = in.name();
    std::vector<uint8_t> bytes(octrwire::kHeaderSize);
    OCTEX_ASSIGN_OR_RETURN(size_t got, readUpTo(in, bytes.data(), bytes.size()));
    if (got == bytes.size()) {  // a header longer than this version's (a later minor version)
        const uint32_t headerSize = le::get<uint32_t>(bytes.data() + container::kOffHeaderSize);
        if (headerSize > bytes.size() && headerSize <= container::kMaxHeaderSize) {
            bytes.resize(headerSize);
            OCTEX_ASSIGN_OR_RETURN(const size_t more, readUpTo(in, bytes.data() + got, bytes.size() - got));
            got += more;
        }
    }
    bytes.resize(got);
    // SPEC §9: a stream that is no .octr, or whose header is bad (SPEC §9.1), is refused before the
    // rest is read, and one whose size is over the caller's limit at once.
    OctrHeader header;
    OCTEX_RETURN_IF_ERROR(parseOctrHeader(bytes.data(), bytes.size(), options, header).withContext(name));
    const uint64_t declared = octrFileBytes(header);
    if (declared > options.maxStreamBytes)
        return limitExceeded(name + ": the header says the file holds " + std::to_string(declared) +
                             " bytes, over the limit of " + std::to_string(options.maxStreamBytes) +
                             " bytes for a .octr read whole from a stream");
    // Grows as bytes arrive, so a header that lies allocates no more than the
    // stream holds; reads one byte past the declared size, which fromBytes() refuses.
    while (bytes.size() <= declared) {
        const size_t at = bytes.size();
        bytes.resize(size_t(std::min<uint64_t>(declared + 1, at + (uint64_t(1) << 20))));
        OCTEX_ASSIGN_OR_RETURN(const size_t n, readUpTo(in, bytes.data() + at, bytes.size() - at));
        bytes.resize(at + n);
        if (n == 0) break;
    }
    return fromBytes(std::move(bytes), name, options);
}

Result<std::unique_ptr<OctrFile>> OctrFile::fromBytes(std::vector<uint8_t> bytes, const std::string& name,
                                                      const OctrReadOptions& options) {
    auto impl = std::make_unique<Impl>();
    impl->name = name;
    impl->options = options;
    impl->owned = std::move(bytes);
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
