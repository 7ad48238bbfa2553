// Checksummed sequential I/O: XXH3-64 over every byte written or consumed.
#include "hashed_io.h"

#include <algorithm>
#include <cstring>

namespace octex {

namespace {
constexpr size_t kReadBuffer = 64 * 1024;
}

HashingWriter::HashingWriter(OutputStream& out) : m_out(out), m_state(XXH3_createState()) {
    XXH3_64bits_reset(m_state);
}
HashingWriter::~HashingWriter() { XXH3_freeState(m_state); }

Status HashingWriter::write(const void* data, size_t n) {
    XXH3_64bits_update(m_state, data, n);
    m_written += n;
    return m_out.write(data, n);
}

uint64_t HashingWriter::digest() const { return XXH3_64bits_digest(m_state); }

HashingReader::HashingReader(InputStream& in) : m_in(in), m_state(XXH3_createState()), m_buffer(kReadBuffer) {
    XXH3_64bits_reset(m_state);
}
HashingReader::~HashingReader() { XXH3_freeState(m_state); }

Result<HashingReader::Span> HashingReader::available() {
    if (m_pos == m_end) {
        OCTEX_ASSIGN_OR_RETURN(const size_t got, m_in.read(m_buffer.data(), m_buffer.size()));
        m_pos = 0;
        m_end = got;
    }
    return Span{m_buffer.data() + m_pos, m_end - m_pos};
}

void HashingReader::consume(size_t n) {
    XXH3_64bits_update(m_state, m_buffer.data() + m_pos, n);
    m_pos += n;
    m_offset += n;
}

Status HashingReader::readExactImpl(void* data, size_t n, const char* what, bool hashed) {
    auto* out = static_cast<uint8_t*>(data);
    while (n > 0) {
        OCTEX_ASSIGN_OR_RETURN(const Span span, available());
        if (span.size == 0)
            return invalidData(std::string("truncated: the stream ends in the ") + what + " at byte " +
                               std::to_string(m_offset));
        const size_t take = std::min(n, span.size);
        std::memcpy(out, span.data, take);
        if (hashed) {
            consume(take);
        } else {
            m_pos += take;
            m_offset += take;
        }
        out += take;
        n -= take;
    }
    return Status::ok();
}

Status HashingReader::readExact(void* data, size_t n, const char* what) { return readExactImpl(data, n, what, true); }

Status HashingReader::readExactUnhashed(void* data, size_t n, const char* what) {
    return readExactImpl(data, n, what, false);
}

uint64_t HashingReader::digest() const { return XXH3_64bits_digest(m_state); }

}  // namespace octex
