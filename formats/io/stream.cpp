// Memory and FILE* byte streams.
#include "octex/stream.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace octex {

Result<size_t> readUpTo(InputStream& in, void* data, size_t n) {
    auto* out = static_cast<uint8_t*>(data);
    size_t got = 0;
    while (got < n) {
        OCTEX_ASSIGN_OR_RETURN(const size_t r, in.read(out + got, n - got));
        if (r == 0) break;
        got += r;
    }
    return got;
}

Result<size_t> PrefixedInputStream::read(void* data, size_t n) {
    size_t got = 0;
    if (m_read < m_prefix.size()) {
        got = std::min(n, size_t(m_prefix.size() - m_read));
        std::memcpy(data, m_prefix.data() + m_read, got);
    } else {
        OCTEX_ASSIGN_OR_RETURN(got, m_rest.read(data, n));
    }
    m_read += got;
    return got;
}

Status MemoryOutputStream::write(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    m_bytes.insert(m_bytes.end(), p, p + n);
    return Status::ok();
}

Result<size_t> MemoryInputStream::read(void* data, size_t n) {
    const size_t r = std::min(n, m_size - m_pos);
    if (r) std::memcpy(data, m_data + m_pos, r);
    m_pos += r;
    return r;
}

Status FileOutputStream::write(const void* data, size_t n) {
    if (n && std::fwrite(data, 1, n, m_file) != n) return ioError(m_name + ": write failed: " + std::strerror(errno));
    m_written += n;
    return Status::ok();
}

Status FileOutputStream::flush() {
    if (std::fflush(m_file) != 0) return ioError(m_name + ": write failed: " + std::strerror(errno));
    return Status::ok();
}

Result<size_t> FileInputStream::read(void* data, size_t n) {
    const size_t r = std::fread(data, 1, n, m_file);
    if (r < n && std::ferror(m_file)) return ioError(m_name + ": read failed: " + std::strerror(errno));
    m_read += r;
    return r;
}

}  // namespace octex
