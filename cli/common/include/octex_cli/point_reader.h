// oct-sample's points (DESIGN.md §12): `x y z` text lines, or float64 triples.
//
// Text: one point per line, three numbers (std::from_chars, general format;
// a leading '+' is allowed) separated by spaces or tabs; blank lines and
// '#' comments (to the end of the line) are skipped; a line longer than 4096
// bytes is an error. Binary: float64 little-endian x, y, z, 24 bytes a point,
// any bit pattern (NaN too); a partial point at the end is an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "octex/status.h"
#include "octex/stream.h"

namespace octex::cli {

/// Bytes a PointReader asks of its input per read, by default.
inline constexpr size_t kPointReadBytes = size_t(1) << 20;

/// The points of one input, a chunk at a time: a chunk is read and checked
/// whole, so a chunk's bad line is found before any of its points is used.
class PointReader {
public:
    /// `in` must outlive the reader. `readBytes` (> 0): bytes asked of `in`
    /// per read (the fuzz target asks few, so lines span reads).
    PointReader(InputStream& in, bool binary, size_t readBytes = kPointReadBytes);

    /// Replaces xyz by the next points, at most `max` (3 doubles each); none
    /// at the end of the input. InvalidData naming the input and the line for
    /// a malformed text point ("pts.txt: line 3: expected three numbers 'x y z',
    /// got 'a b'"), or the stray bytes of a partial binary point; the
    /// stream's error when a read fails.
    Status next(std::vector<double>& xyz, size_t max);

private:
    Result<bool> refill();
    Status nextText(std::vector<double>& xyz, size_t max);
    Status nextBinary(std::vector<double>& xyz, size_t max);
    Status lineError(uint64_t line, const std::string& what) const;

    InputStream& m_in;
    const bool m_binary;
    const size_t m_readBytes;
    std::vector<char> m_buf;
    size_t m_begin = 0, m_end = 0;
    bool m_eof = false;
    uint64_t m_line = 0;  // text lines consumed
};

}  // namespace octex::cli
