// OctrFile: opening (a file read by tiles, or a stream read whole), the tile cache and look-up sessions.
#include <algorithm>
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
    s.colourDepth = header.colourDepth;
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

namespace {

/// A Sampler's view: tile 0, and every tile it was given since release(),
/// pinned in the file's cache (the Sampler bounds them through heldBlocks()).
class OctrSession final : public NodeSession {
public:
    explicit OctrSession(const OctrFile::Impl& file)
        : m_file(file), m_decode([&file](uint32_t tile) { return file.decode(tile); }) {}
    ~OctrSession() override { release(); }

    const NodeBlock& top() override { return m_file.top->block; }

    Result<const NodeBlock*> linked(uint32_t link) override {
        if (link >= m_file.header.tileCount - 1)  // tile 0's check makes this unreachable from a look-up
            return invalidData(m_file.name + ": link " + std::to_string(link) + " names no tile");
        const uint32_t tile = link + 1;
        if (m_last && m_lastNumber == tile) return &m_last->block;
        if (const octr::DecodedTile* held = find(tile)) {
            m_last = held;
        } else {
            bool hit = false;
            auto pinned = m_file.cache->pin(tile, m_decode, hit);
            if (!pinned) return pinned.status().withContext(m_file.name);
            m_hits += hit;
            m_last = *pinned;
            insert(tile, m_last);
        }
        m_lastNumber = tile;
        return &m_last->block;
    }

    size_t heldBlocks() const override { return m_held.size(); }

    void release() override {
        for (const uint32_t tile : m_held) m_file.cache->unpin(tile);
        if (!m_held.empty()) m_file.cache->trim();
        m_file.cache->addHits(m_hits);
        m_hits = 0;
        m_held.clear();
        std::fill(m_table.begin(), m_table.end(), Entry{});
        m_last = nullptr;
    }

private:
    // The tiles held, by number: open addressing, at most half full.
    struct Entry {
        uint32_t tile = 0;  // 0: a free entry (tile 0 is never linked)
        const octr::DecodedTile* decoded = nullptr;
    };
    size_t home(uint32_t tile) const { return (tile * 2654435761u) & (m_table.size() - 1); }
    const octr::DecodedTile* find(uint32_t tile) const {
        if (m_table.empty()) return nullptr;
        for (size_t i = home(tile);; i = (i + 1) & (m_table.size() - 1)) {
            if (m_table[i].tile == tile) return m_table[i].decoded;
            if (m_table[i].tile == 0) return nullptr;
        }
    }
    void insert(uint32_t tile, const octr::DecodedTile* decoded) {
        m_held.push_back(tile);
        if (2 * m_held.size() > m_table.size()) {  // grow, and put every held tile back
            std::vector<Entry> old = std::move(m_table);
            m_table.assign(std::max<size_t>(64, 2 * old.size()), Entry{});
            for (const Entry& e : old)
                if (e.tile != 0) place(e.tile, e.decoded);
        }
        place(tile, decoded);
    }
    void place(uint32_t tile, const octr::DecodedTile* decoded) {
        size_t i = home(tile);
        while (m_table[i].tile != 0) i = (i + 1) & (m_table.size() - 1);
        m_table[i] = {tile, decoded};
    }

    const OctrFile::Impl& m_file;
    const octr::TileCache::Decode m_decode;
    std::vector<uint32_t> m_held;  // in the order pinned
    std::vector<Entry> m_table;
    uint64_t m_hits = 0;                        // pins the cache answered, not yet added to its count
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
    std::vector<uint8_t> bytes(octrwire::kMinHeaderSize);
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

OctrCacheStats OctrFile::cacheStats() const { return m_impl->cache->stats(); }

}  // namespace octex
