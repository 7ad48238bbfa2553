// Streaming raw / zstd bodies over the checksummed reader and writer.
#include "body_codec.h"

#include <algorithm>
#include <cstring>

namespace octex {

namespace {
constexpr size_t kChunk = 64 * 1024;
// Refuse frames that ask for more than 2^27 bytes of window (zstd's own default limit).
constexpr int kMaxWindowLog = 27;
}  // namespace

BodyWriter::BodyWriter(HashingWriter& out, int zstdLevel) : m_out(out) {
    if (zstdLevel > 0) {
        m_zstd = ZSTD_createCCtx();
        ZSTD_CCtx_setParameter(m_zstd, ZSTD_c_compressionLevel, zstdLevel);
        ZSTD_CCtx_setParameter(m_zstd, ZSTD_c_checksumFlag, 0);  // the trailer checksums all
        m_encoded.resize(ZSTD_CStreamOutSize());
    }
    m_in.reserve(kChunk);
}

BodyWriter::~BodyWriter() { ZSTD_freeCCtx(m_zstd); }

Status BodyWriter::write(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    while (n > 0) {
        const size_t take = std::min(n, kChunk - m_in.size());
        m_in.insert(m_in.end(), p, p + take);
        p += take;
        n -= take;
        if (m_in.size() == kChunk) OCTEX_RETURN_IF_ERROR(flushBuffer());
    }
    return Status::ok();
}

Status BodyWriter::flushBuffer() {
    if (!m_zstd) {
        OCTEX_RETURN_IF_ERROR(m_out.write(m_in.data(), m_in.size()));
        m_in.clear();
        return Status::ok();
    }
    ZSTD_inBuffer in{m_in.data(), m_in.size(), 0};
    while (in.pos < in.size) {
        ZSTD_outBuffer out{m_encoded.data(), m_encoded.size(), 0};
        const size_t r = ZSTD_compressStream2(m_zstd, &out, &in, ZSTD_e_continue);
        if (ZSTD_isError(r)) return internalError(std::string("zstd: ") + ZSTD_getErrorName(r));
        OCTEX_RETURN_IF_ERROR(m_out.write(m_encoded.data(), out.pos));
    }
    m_in.clear();
    return Status::ok();
}

Status BodyWriter::finish() {
    OCTEX_RETURN_IF_ERROR(flushBuffer());
    if (!m_zstd) return Status::ok();
    ZSTD_inBuffer in{nullptr, 0, 0};
    size_t remaining;
    do {
        ZSTD_outBuffer out{m_encoded.data(), m_encoded.size(), 0};
        remaining = ZSTD_compressStream2(m_zstd, &out, &in, ZSTD_e_end);
        if (ZSTD_isError(remaining)) return internalError(std::string("zstd: ") + ZSTD_getErrorName(remaining));
        OCTEX_RETURN_IF_ERROR(m_out.write(m_encoded.data(), out.pos));
    } while (remaining != 0);
    return Status::ok();
}

BodyReader::BodyReader(HashingReader& in, bool zstd) : m_in(in) {
    if (zstd) {
        m_zstd = ZSTD_createDCtx();
        ZSTD_DCtx_setParameter(m_zstd, ZSTD_d_windowLogMax, kMaxWindowLog);
        m_decoded.resize(ZSTD_DStreamOutSize());
    }
}

BodyReader::~BodyReader() { ZSTD_freeDCtx(m_zstd); }

Result<size_t> BodyReader::decodeSome() {
    OCTEX_ASSIGN_OR_RETURN(const HashingReader::Span span, m_in.available());
    if (span.size == 0)
        return invalidData("truncated: the stream ends in the compressed body at byte " +
                           std::to_string(m_in.offset()));
    ZSTD_inBuffer in{span.data, span.size, 0};
    ZSTD_outBuffer out{m_decoded.data(), m_decoded.size(), 0};
    const size_t r = ZSTD_decompressStream(m_zstd, &out, &in);
    m_in.consume(in.pos);
    if (ZSTD_isError(r))
        return invalidData(std::string("corrupt compressed body at byte ") + std::to_string(m_in.offset()) + ": " +
                           ZSTD_getErrorName(r));
    m_frameDone = r == 0;
    return out.pos;
}

Status BodyReader::refill() {
    m_pos = m_end = 0;
    while (m_end == 0) {
        if (m_frameDone) return invalidData("the compressed body ends inside the tree");
        OCTEX_ASSIGN_OR_RETURN(m_end, decodeSome());
    }
    return Status::ok();
}

Status BodyReader::readExact(void* data, size_t n, const char* what) {
    if (!m_zstd) return m_in.readExact(data, n, what);
    auto* out = static_cast<uint8_t*>(data);
    while (n > 0) {
        if (m_pos == m_end) OCTEX_RETURN_IF_ERROR(refill());
        const size_t take = std::min(n, m_end - m_pos);
        std::memcpy(out, m_decoded.data() + m_pos, take);
        m_pos += take;
        out += take;
        n -= take;
    }
    return Status::ok();
}

Status BodyReader::finish() {
    if (!m_zstd) return Status::ok();
    if (m_pos != m_end) return invalidData("data after the end of the tree in the compressed body");
    // Drive the decoder to the end of its frame: it must yield no more bytes.
    while (!m_frameDone) {
        OCTEX_ASSIGN_OR_RETURN(const size_t decoded, decodeSome());
        if (decoded > 0) return invalidData("data after the end of the tree in the compressed body");
    }
    return Status::ok();
}

}  // namespace octex
