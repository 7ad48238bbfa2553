// openForReading: open(2), fstat(2), and the refusals every reader of a path shares.
#include "open_for_reading.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace octex::detail {

OpenedFile::~OpenedFile() {
    if (m_fd >= 0) ::close(m_fd);
}

int OpenedFile::release() {
    const int fd = m_fd;
    m_fd = -1;
    return fd;
}

Result<OpenedFile> openForReading(const std::string& path, OpenAccepts accepts) {
    const bool regularOnly = accepts == OpenAccepts::RegularOnly;
    const Status notRegular = invalidData("is not a regular file (a device, FIFO or socket): refused");
    // O_NONBLOCK: a FIFO opens at once instead of waiting for a writer (it is refused below).
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (regularOnly ? O_NONBLOCK : 0));
    if (fd < 0) {
        if (regularOnly && errno == ENXIO) return notRegular;  // a socket
        return ioError(std::strerror(errno));
    }
    struct stat st;
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        return ioError(std::strerror(err));
    }
    OpenedFile file(fd, st);
    if (S_ISDIR(st.st_mode)) return ioError("is a directory");
    if (regularOnly && !S_ISREG(st.st_mode)) return notRegular;
    return Result<OpenedFile>(std::move(file));
}

}  // namespace octex::detail
