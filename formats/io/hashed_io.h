// Checksummed sequential I/O shared by the octex container formats (internal).
//
// Both .oct and .octr end with an XXH3-64 checksum of every byte before it.
// HashingWriter hashes what it forwards; HashingReader buffers its input and
// hashes exactly the bytes the parser consumes, so a parser (or a zstd
// decoder fed from available()/consume()) never reads past what it uses.
#pragma once

#include <xxhash.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "octex/stream.h"

namespace octex {

class HashingWriter {
public:
    explicit HashingWriter(OutputStream& out);
    ~HashingWriter();
    HashingWriter(const HashingWriter&) = delete;
    HashingWriter& operator=(const HashingWriter&) = delete;

    /// Writes and hashes n bytes.
    Status write(const void* data, size_t n);
    /// Writes without hashing (the checksum itself).
    Status writeUnhashed(const void* data, size_t n) { return m_out.write(data, n); }
    /// XXH3-64 of the bytes written so far.
    uint64_t digest() const;
    uint64_t bytesWritten() const { return m_written; }

private:
    OutputStream& m_out;
    XXH3_state_t* m_state;
    uint64_t m_written = 0;
};

class HashingReader {
public:
    explicit HashingReader(InputStream& in);
    ~HashingReader();
    HashingReader(const HashingReader&) = delete;
    HashingReader& operator=(const HashingReader&) = delete;

    /// Reads and hashes exactly n bytes; InvalidData "truncated ... in the <what>" at the end.
    Status readExact(void* data, size_t n, const char* what);
    /// Reads exactly n bytes without hashing them (the stored checksum).
    Status readExactUnhashed(void* data, size_t n, const char* what);
    /// Buffered bytes not consumed yet, refilling when none are left; empty only at the end.
    struct Span {
        const uint8_t* data;
        size_t size;
    };
    Result<Span> available();
    /// Hashes and consumes the first n bytes of available() (n <= its size).
    void consume(size_t n);
    /// XXH3-64 of the bytes consumed so far.
    uint64_t digest() const;
    /// Bytes consumed so far: the offset of the next byte in the stream.
    uint64_t offset() const { return m_offset; }
    const std::string& name() const { return m_in.name(); }

private:
    Status readExactImpl(void* data, size_t n, const char* what, bool hashed);
    InputStream& m_in;
    XXH3_state_t* m_state;
    std::vector<uint8_t> m_buffer;
    size_t m_pos = 0, m_end = 0;
    uint64_t m_offset = 0;
};

}  // namespace octex
