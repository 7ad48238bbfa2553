// The .octr tiled render file: writer, and a reader that loads tiles on demand.
//
// Every byte is specified in formats/octr/SPEC.md. In short: a fixed header,
// canonical JSON metadata (as .oct), a tile index, the tiles, and a trailer
// whose XXH3-64 covers the directory (header, metadata, index). The tree is
// stored breadth-first and cut at the tile depth T: tile 0 holds depths
// 0..T-1, and every interior node at depth T roots one more tile holding its
// whole subtree. Every interior node has a mip value, so the first levels
// alone are a valid coarser texture, and (format 2.0 on) its flags bit 7 says
// whether minification may use it (mip.h, minifiableNodes); the header (2.1
// on) says at which depth colour begins (TextureInfo::colourDepth). Each tile carries
// its own XXH3-64 in the index, verified (with the tile's structure) when the
// tile is loaded.
//
// The reader verifies the directory and decodes tile 0 when it opens; tiles
// 1..N are read (pread, into a buffer of their own: the file is never mapped)
// and decoded on first touch into node blocks (node_block.h) held in a cache
// under a byte budget (clock eviction of unpinned tiles; a pin of a resident
// tile takes no lock). A stream (stdin, a pipe) cannot be read by tiles:
// it is read whole, under a limit. It is a TextureAccess: Samplers on any
// number of threads share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "octex/input_file.h"
#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octree.h"
#include "octex/status.h"
#include "octex/stream.h"
#include "octex/texture_file_access.h"

namespace octex {

/// The format version this library writes; it reads 1.0 up to this version
/// (and later minor versions, whose additions are skippable by design). A 1.x
/// file's validity for minification is derived from its normal flags when a
/// tile is decoded (SPEC.md §7.3).
inline constexpr uint16_t kOctrVersionMajor = 2;
inline constexpr uint16_t kOctrVersionMinor = 1;

/// How one tile is stored.
enum class OctrTileEncoding : uint8_t {
    Raw = 0,   ///< the tile's bytes as they are
    Zstd = 1,  ///< the tile's bytes as one zstd frame
};

/// Leaves per tile the automatic tile depth aims at (SPEC.md §5.1).
inline constexpr uint64_t kOctrAutoTileLeaves = 16384;

struct OctrWriteOptions {
    /// The tile depth T (1..maxDepth), or 0 for the automatic choice:
    /// chooseOctrTileDepth().
    int tileDepth = 0;
    /// Store every tile as a zstd frame (each tile on its own).
    bool compress = false;
    int zstdLevel = 9;  ///< 1..19 when compress
    /// The nodes the file marks valid for minification (flags bit 7, SPEC.md
    /// §7.3): minifiableNodes(tree, tolerance) of the tree being written, for
    /// the caller's bleed tolerance (the caller keeps it alive during the
    /// call). nullptr: minifiableNodes(tree, kDefaultBleedTolerance), computed
    /// by writeOctr.
    const Minifiability* validity = nullptr;
};

/// The automatic tile depth (SPEC.md §5.1): the shallowest T in 1..maxDepth
/// at which the mean tile (tile 0 included) holds at most
/// kOctrAutoTileLeaves leaves, i.e. leaves / (1 + interior nodes at depth T)
/// <= kOctrAutoTileLeaves; when no depth qualifies, the depth with the most
/// tiles (the shallowest of those).
int chooseOctrTileDepth(const Octree& tree);

/// Writes `tree` as .octr with `metadata` (a JSON object; written canonical,
/// its "layout" member set from the tree, as writeOct does). Sequential, never
/// seeks (all tiles are built in memory first, in parallel on the caller's
/// oneTBB arena). Same tree, metadata and options, same bytes, whatever the
/// number of threads. InvalidArgument when an interior node has no mip value
/// (run computeMipValues() first), options.validity does not hold one entry
/// per node, the tile depth is not 0..maxDepth, the
/// metadata is not a JSON object, or the layout, depth or root cube is
/// invalid; the stream's error when a write fails.
Status writeOctr(OutputStream& out, const Octree& tree, const std::string& metadata,
                 const OctrWriteOptions& options = {});

/// The header fields as read from a file (SPEC.md §3).
struct OctrHeader {
    uint16_t versionMajor = kOctrVersionMajor, versionMinor = kOctrVersionMinor;
    uint32_t headerSize = 0;
    ChannelLayout layout;
    RootCube root;
    int maxDepth = 0;
    int tileDepth = 0;
    int leafDepth = 0;  ///< the depth of every leaf, or 0 when they are at several depths (or none)
    /// No leaf and no held value lies above this depth (2.1 on; TextureInfo::colourDepth), or 0: not said.
    int colourDepth = 0;
    uint64_t nodeCount = 0, leafCount = 0, heldCount = 0, mipCount = 0;
    uint32_t tileCount = 0;  ///< tiles, tile 0 included (>= 1)
    uint32_t metadataBytes = 0;
    uint64_t indexOffset = 0, tilesOffset = 0, tilesBytes = 0;
};

/// One entry of the tile index (SPEC.md §6).
struct OctrTileEntry {
    uint64_t offset = 0;        ///< of the stored bytes, from the start of the file
    uint32_t storedBytes = 0;   ///< bytes in the file
    uint32_t decodedBytes = 0;  ///< bytes once decoded (= storedBytes when raw)
    OctrTileEncoding encoding = OctrTileEncoding::Raw;
    uint64_t checksum = 0;  ///< XXH3-64 of the stored bytes
};

/// What one tile holds, per level from its root down.
struct OctrTileInfo {
    int rootDepth = 0;
    std::vector<uint32_t> nodesPerLevel;   ///< [0] is the root's level
    std::vector<uint32_t> heldPerLevel;    ///< held values of each level's nodes
    std::vector<uint32_t> leavesPerLevel;  ///< leaves one level below each node level
    /// Nodes of each level not valid for minification: flags bit 7 clear as
    /// decoded (a 1.x file's derived from its normal flags, SPEC.md §7.3).
    std::vector<uint32_t> invalidPerLevel;
    uint64_t nodes = 0, leaves = 0, held = 0;
};

/// The tile cache's counters (tiles 1..N; tile 0 is decoded at open and kept).
struct OctrCacheStats {
    uint64_t tilesLoaded = 0;  ///< tiles decoded into the cache
    uint64_t hits = 0;         ///< requests the cache answered
    uint64_t evictions = 0;    ///< tiles dropped to stay under the budget
    uint64_t residentTiles = 0;
    uint64_t residentBytes = 0;  ///< decoded bytes of the tiles in the cache
    /// Times a session took the cache's lock (to load a tile, or to find one
    /// that another session was loading), and of those the times it had to
    /// wait for another thread to let go: a pin of a resident tile takes none.
    uint64_t lockAcquisitions = 0, lockWaits = 0;
};

struct OctrReadOptions {
    /// Decoded bytes the tile cache keeps (tiles 1..N). A tile a session
    /// holds (NodeSession pins what it returned until release(); a Sampler
    /// releases past Sampler::kMaxHeldBlocks) is not evicted, so the memory
    /// in use may exceed the budget by those tiles. The cache keeps at least
    /// the tile loaded last, whatever the budget.
    size_t cacheBytes = size_t(256) << 20;
    /// The largest decoded tile accepted (a crafted index cannot make the
    /// reader allocate more than this for one tile).
    uint32_t maxTileBytes = 1u << 30;
    uint32_t maxMetadataBytes = kMaxMetadataBytes;
    /// The largest file read() (and open() of a pipe or device) reads whole:
    /// past it, LimitExceeded as soon as the header says so.
    uint64_t maxStreamBytes = uint64_t(16) << 30;
};

/// An open .octr file. Thread-safe: sessions, look-ups, tile loads and the
/// const members may be used from any number of threads. It must outlive the
/// sessions made from it.
class OctrFile final : public TextureFile {
public:
    /// Opens the file at `path` and verifies its directory (header, metadata,
    /// index, trailer) and tile 0; the file stays open and tiles are read from
    /// it as they are needed (a pipe or device is read whole instead, as
    /// read()). Io naming the path when it cannot be opened or read; otherwise
    /// the errors of fromBytes(). A file truncated or replaced while open makes
    /// the tiles read after it an error: Io "PATH: tile K: cannot read ...:
    /// the file now ends at byte B" past its new end, or the tile's checksum
    /// mismatch (InvalidData) where its bytes changed.
    static Result<std::unique_ptr<OctrFile>> open(const std::string& path, const OctrReadOptions& options = {});
    /// The same for a file already open (InputFile::open), named by its path;
    /// the OctrFile keeps it. A pipe or device is read whole (read()).
    static Result<std::unique_ptr<OctrFile>> open(std::unique_ptr<InputFile> file, const OctrReadOptions& options = {});
    /// Reads a .octr whole from a stream (stdin, a pipe), named by in.name():
    /// the header first, so a stream that is no .octr (or a bad header) is
    /// refused before anything more is read, and LimitExceeded at once when
    /// the size the header gives is over options.maxStreamBytes; then the
    /// bytes it gives (as they arrive: a header that lies costs no more than
    /// the stream holds). The errors of fromBytes() and the stream's (Io).
    static Result<std::unique_ptr<OctrFile>> read(InputStream& in, const OctrReadOptions& options = {});
    /// The same over bytes it takes. `name` names it in messages. InvalidData
    /// (the message names the part and, for a tile, its number) for a
    /// malformed, truncated or corrupt file; Unsupported for a newer major
    /// version; LimitExceeded past the options' limits.
    static Result<std::unique_ptr<OctrFile>> fromBytes(std::vector<uint8_t> bytes, const std::string& name,
                                                       const OctrReadOptions& options = {});
    ~OctrFile() override;
    OctrFile(const OctrFile&) = delete;
    OctrFile& operator=(const OctrFile&) = delete;

    const TextureInfo& info() const override;
    /// A session: tile 0's block (linkDepth T-1), and linked(link) loads tile
    /// link + 1 through the cache (rootDepth T, no links). A tile that fails
    /// its checksum or structure is an error "NAME: tile K: ..." (InvalidData),
    /// and so is one that cannot be read (Io).
    std::unique_ptr<NodeSession> newSession() const override;

    const std::string& name() const;
    const OctrHeader& header() const;
    /// The metadata object as stored (canonical JSON).
    const std::string& metadata() const override;
    TextureFormat format() const override { return TextureFormat::Octr; }
    const std::vector<OctrTileEntry>& tiles() const;
    uint64_t fileBytes() const;
    /// The trailer's XXH3-64 of the directory, verified.
    uint64_t checksum() const;

    /// Decodes and verifies tile `tile` (0..tileCount-1) outside the cache.
    Result<OctrTileInfo> tileInfo(uint32_t tile) const;
    /// Verifies every tile (checksum and structure) and that the tiles
    /// together hold the header's counts. The first fault names its tile.
    Status verifyAllTiles() const;
    /// The whole tree, rebuilt in depth-first order (the canonical Octree),
    /// with its held values and the mip value of every node, whatever its
    /// flags bit 7 (validity) says: the Octree's mip bit means "has a mip
    /// value" again. Verifies every tile as verifyAllTiles().
    Result<Octree> toOctree(const OctreeLimits& limits = {}) const;

    OctrCacheStats cacheStats() const;

    struct Impl;

private:
    explicit OctrFile(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

}  // namespace octex
