// Memory and FILE* byte streams.
#include "octex/stream.h"

#include <cerrno>
#include <cstring>

namespace octex {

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
    if (n && std::fwrite(data, 1, n, m_file) != n)
        return ioError(m_name + ": write failed: " + std::strerror(errno));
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
