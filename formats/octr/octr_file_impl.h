// The state of an open .octr file: its bytes, directory, tile 0 and tile cache (internal).
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "octex/octr_file.h"
#include "octr_tile.h"

namespace octex {

struct OctrFile::Impl {
    ~Impl();

    std::string name;
    OctrReadOptions options;
    // The file's bytes: a read-only mapping (mapped != nullptr) or an owned buffer.
    void* mapped = nullptr;
    size_t mappedBytes = 0;
    std::vector<uint8_t> owned;
    const uint8_t* data = nullptr;
    size_t size = 0;

    OctrHeader header;
    std::string metadata;
    std::vector<OctrTileEntry> tiles;
    uint64_t checksum = 0;
    TextureInfo info;
    std::shared_ptr<const octr::DecodedTile> top;  // tile 0, kept for the file's life

    /// What tile `tile` must be (SPEC.md §7.3).
    octr::TileShape shape(uint32_t tile) const;
    /// Decodes and verifies tile `tile` outside the cache; errors say "tile K: ...".
    /// (Errors here never name the file: the public entry points add it.)
    Result<std::shared_ptr<const octr::DecodedTile>> decode(uint32_t tile) const;
    /// Tile `tile` (1..N) from the cache, decoding it on a miss.
    Result<std::shared_ptr<const octr::DecodedTile>> load(uint32_t tile) const;

    // The cache of tiles 1..N: a map and a least-recently-used list, under one mutex.
    struct CacheEntry {
        std::shared_ptr<const octr::DecodedTile> tile;
        std::list<uint32_t>::iterator lru;
    };
    mutable std::mutex mutex;
    mutable std::unordered_map<uint32_t, CacheEntry> cache;
    mutable std::list<uint32_t> lru;  // most recently used first
    mutable OctrCacheStats stats;
};

/// Parses and verifies the directory of `impl.data` (header, metadata, index,
/// trailer) into impl, then decodes tile 0 (SPEC.md §9).
Status openOctrDirectory(OctrFile::Impl& impl);

}  // namespace octex
