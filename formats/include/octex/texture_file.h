// Opening a texture file of either kind for look-ups: .oct or .octr, by its magic.
//
// Tools that only read a texture (oct-sample, oct-render, oct2atlas) take
// either file. openTextureFile() sniffs the first 8 bytes: a render file
// (.octr) is opened with OctrFile (tiles read and decoded on demand under a
// cache budget); an editing file (.oct) is read whole with readOct() and kept
// in memory. Both come back as a TextureAccess that Samplers share. A stream
// (stdin, a pipe) is refused as soon as its first 8 bytes are neither magic
// number; a .octr from a stream is read whole, under a limit.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "octex/lookup.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/status.h"

namespace octex {

/// The two container formats.
enum class TextureFormat : uint8_t {
    Oct = 0,   ///< the depth-first editing file, read whole into memory
    Octr = 1,  ///< the tiled render file, tiles loaded on demand
};

/// "oct" or "octr".
const char* toString(TextureFormat f);

struct TextureOpenOptions {
    /// Limits for a .oct file (its whole tree is read into memory:
    /// oct.limits.maxMemoryBytes bounds it).
    OctReadOptions oct;
    /// Limits and cache budget for a .octr file (octr.maxStreamBytes bounds
    /// one read whole from a stream).
    OctrReadOptions octr;
};

/// Opens `pathOrDash` ("-" = stdin) as a .oct or a .octr file, decided by its
/// magic number, and says which in `*format` when given. A stream (stdin, a
/// pipe, a device) is read as it comes: InvalidData right after its first 8
/// bytes when they are neither magic number; a .oct is streamed into its
/// tree, a .octr read whole (OctrFile::read). Io naming the path when it
/// cannot be opened or read; InvalidData when it is neither format or fails
/// its checks; Unsupported for a newer major version; LimitExceeded past the
/// options' limits. Every message starts with the file's name (the path, or
/// "<stdin>").
Result<std::unique_ptr<TextureAccess>> openTextureFile(const std::string& pathOrDash,
                                                       const TextureOpenOptions& options = {},
                                                       TextureFormat* format = nullptr);

}  // namespace octex
