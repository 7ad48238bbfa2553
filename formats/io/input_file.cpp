// InputFile: a path opened by openForReading, read through a FILE* (buffered) or pread.
#include "octex/input_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "open_for_reading.h"

namespace octex {

Result<std::unique_ptr<InputFile>> InputFile::open(const std::string& path) {
    auto opened = detail::openForReading(path, detail::OpenAccepts::AnyButDirectory);
    if (!opened) return opened.status().withContext(path);
    const bool regular = S_ISREG(opened->status().st_mode);
    const uint64_t size = regular ? uint64_t(opened->status().st_size) : 0;
    std::FILE* file = ::fdopen(opened->fd(), "rb");
    if (!file) return ioError(path + ": " + std::strerror(errno));
    opened->release();  // the FILE* closes it
    return std::unique_ptr<InputFile>(new InputFile(file, path, regular, size));
}

InputFile::InputFile(std::FILE* file, const std::string& path, bool regular, uint64_t size)
    : m_file(file), m_stream(file, path), m_regular(regular), m_size(size) {}

InputFile::~InputFile() { std::fclose(m_file); }

Result<size_t> InputFile::read(void* data, size_t n) { return m_stream.read(data, n); }

Result<size_t> InputFile::readAt(uint64_t offset, void* data, size_t n) const {
    auto* out = static_cast<uint8_t*>(data);
    size_t done = 0;
    while (done < n) {
        const ssize_t got = ::pread(::fileno(m_file), out + done, n - done, off_t(offset + done));
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) return ioError(std::strerror(errno));
        if (got == 0) break;
        done += size_t(got);
    }
    return done;
}

}  // namespace octex
