// The state of an open .octr file: where its bytes come from, directory, tile 0 and tile cache (internal).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "octex/input_file.h"
#include "octex/octr_file.h"
#include "octr_tile.h"
#include "octr_tile_cache.h"

namespace octex {

struct OctrFile::Impl {
    std::string name;
    OctrReadOptions options;
    // The file's bytes: read with pread from a regular file (`file`), or owned
    // (a stream read whole). `size` is the file's size when it was opened.
    std::unique_ptr<InputFile> file;
    std::vector<uint8_t> owned;
    uint64_t size = 0;

    /// Copies the n bytes at `offset` into `out`. Io saying so when the read
    /// fails or the file now ends before them (truncated or replaced while
    /// open); the caller names the part and the file.
    Status readAt(uint64_t offset, size_t n, uint8_t* out) const;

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
    /// The cache of tiles 1..N (made once the index is read).
    mutable std::unique_ptr<octr::TileCache> cache;
};

/// Parses and checks the header (SPEC.md §3) from the file's first `available`
/// bytes at `d` (InvalidData "truncated" when they end inside it), all but
/// whether the file's size matches it. Unsupported for a newer major version,
/// LimitExceeded for metadata over the options' limit.
Status parseOctrHeader(const uint8_t* d, uint64_t available, const OctrReadOptions& options, OctrHeader& hd);
/// The bytes a file with this (parsed) header holds, trailer included.
uint64_t octrFileBytes(const OctrHeader& hd);

/// Reads, parses and verifies the directory of the file (header, metadata,
/// index, trailer) into impl, then decodes tile 0 (SPEC.md §9).
Status openOctrDirectory(OctrFile::Impl& impl);

}  // namespace octex
