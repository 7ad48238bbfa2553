// The body of a container: raw bytes or one zstd frame, streamed (internal).
//
// BodyWriter encodes what it is given and writes it through a HashingWriter;
// BodyReader decodes from a HashingReader, consuming only the bytes of the
// body, so that the trailer after it is read next.
#pragma once

#include <zstd.h>

#include <vector>

#include "hashed_io.h"

namespace octex {

class BodyWriter {
public:
    /// zstdLevel <= 0: raw.
    BodyWriter(HashingWriter& out, int zstdLevel);
    ~BodyWriter();
    BodyWriter(const BodyWriter&) = delete;
    BodyWriter& operator=(const BodyWriter&) = delete;

    Status write(const void* data, size_t n);
    /// Ends the body (the zstd frame); nothing may be written after.
    Status finish();

private:
    Status flushBuffer();
    HashingWriter& m_out;
    ZSTD_CCtx* m_zstd = nullptr;
    std::vector<uint8_t> m_in, m_encoded;
};

class BodyReader {
public:
    BodyReader(HashingReader& in, bool zstd);
    ~BodyReader();
    BodyReader(const BodyReader&) = delete;
    BodyReader& operator=(const BodyReader&) = delete;

    /// Reads exactly n decoded bytes; InvalidData when the body ends first.
    Status readExact(void* data, size_t n, const char* what);
    /// Checks the body ends here: for zstd, that the frame is complete with no
    /// decoded bytes left over. InvalidData otherwise.
    Status finish();

private:
    Status refill();
    /// Feeds the decoder what the stream has next, decoding into m_decoded
    /// from its start; returns the bytes decoded (m_frameDone set at the
    /// frame's end). InvalidData when the stream ends or the frame is corrupt.
    Result<size_t> decodeSome();
    HashingReader& m_in;
    ZSTD_DCtx* m_zstd = nullptr;
    bool m_frameDone = false;
    std::vector<uint8_t> m_decoded;
    size_t m_pos = 0, m_end = 0;
};

}  // namespace octex
