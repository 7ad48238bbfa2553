// Opening a texture file of either kind for look-ups: .oct or .octr, by its magic.
//
// Tools that only read a texture (oct-sample, oct-render, oct2atlas) take
// either file. openTextureFile() sniffs the first 8 bytes: a render file
// (.octr) is opened with OctrFile (tiles read and decoded on demand under a
// cache budget); an editing file (.oct) is read whole with readOct() and kept
// in memory. Both come back as a TextureAccess that Samplers share. A stream
// (stdin, a pipe: readTextureStream) is refused as soon as its first 8 bytes
// are neither magic number; a .octr from a stream is read whole, under a limit.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "octex/input_file.h"
#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/status.h"
#include "octex/stream.h"
#include "octex/texture_file_access.h"
#include "octex/versions.h"

namespace octex {

/// The bleed tolerance a texture's metadata records ("bleed_tolerance": a
/// number >= 0, or the string "inf"; .oct SPEC §4.4), else
/// kDefaultBleedTolerance. InvalidData naming `name` (the file) for any other
/// value, or metadata that is not a JSON object.
Result<double> bleedToleranceOf(const std::string& metadataJson, const std::string& name);

struct TextureOpenOptions {
    /// Limits for a .oct file (its whole tree is read into memory:
    /// oct.limits.maxMemoryBytes bounds it).
    OctReadOptions oct;
    /// Limits and cache budget for a .octr file (octr.maxStreamBytes bounds
    /// one read whole from a stream).
    OctrReadOptions octr;
    /// Make a .oct ready for minification (lookup.h, DESIGN.md §4) in memory,
    /// as oct-mip would: orNormalFlagsUp(), then computeMipValues() (a tree
    /// octex wrote keeps its flags, and its mip values when it has them), and
    /// look it up through OctreeAccess with the metadata's bleed tolerance. A
    /// .octr carries its mip values and validity already.
    bool minify = false;
};

/// Opens the file `path` names as a .oct or a .octr, decided by its magic
/// number (TextureFile::format() says which). A regular file's .octr is
/// read by tiles (OctrFile::open); a pipe or a device is read as a stream
/// (readTextureStream). Io naming the path when it cannot be opened or read
/// (or is a directory); otherwise the errors of readTextureStream(). `path`
/// is a file's name only: "-" for stdin is the tools' convention, and they
/// call readTextureStream() for it.
Result<std::unique_ptr<TextureFile>> openTextureFile(const std::string& path, const TextureOpenOptions& options = {});

/// The same for a file already open (InputFile::open), which the texture keeps
/// when it is a .octr read by tiles.
Result<std::unique_ptr<TextureFile>> openTextureFile(std::unique_ptr<InputFile> file,
                                                     const TextureOpenOptions& options = {});

/// The format whose magic number the first `size` bytes of a file start
/// with; nothing when they start with neither (or are fewer than 8).
std::optional<TextureFormat> textureFormatOfMagic(const uint8_t* bytes, size_t size);

/// Reads a texture from a stream (stdin, a pipe), which cannot seek, named by
/// in.name(): InvalidData right after its first 8 bytes when they are neither
/// magic number; a .oct is streamed into its tree (readOct), a .octr read
/// whole (OctrFile::read). InvalidData when it fails its format's checks;
/// Unsupported for a newer major version; LimitExceeded past the options'
/// limits; the stream's error (Io) when a read fails. Every message starts
/// with the stream's name.
Result<std::unique_ptr<TextureFile>> readTextureStream(InputStream& in, const TextureOpenOptions& options = {});

}  // namespace octex
