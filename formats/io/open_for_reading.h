// The one place a formats/ input is opened by path, refusing a directory (internal).
//
// fopen() and open() open a directory for reading on Linux, and the first
// read fails with a reason that names no directory; a FIFO opened for reading
// waits for its writer. Every reader that opens a path (InputFile, hence the
// tools' inputs, .oct/.octr textures and camera files; requireRegularFile,
// hence glTF models, their buffers and maps, and images) opens it here.
#pragma once

#include <sys/stat.h>

#include <string>

#include "octex/status.h"

namespace octex::detail {

/// A descriptor open for reading and what fstat said of it; closed on
/// destruction unless released. Move-only.
class OpenedFile {
public:
    OpenedFile(int fd, const struct stat& st) : m_fd(fd), m_stat(st) {}
    OpenedFile(OpenedFile&& o) noexcept : m_fd(o.m_fd), m_stat(o.m_stat) { o.m_fd = -1; }
    OpenedFile& operator=(OpenedFile&&) = delete;
    OpenedFile(const OpenedFile&) = delete;
    ~OpenedFile();

    int fd() const { return m_fd; }
    const struct stat& status() const { return m_stat; }
    /// The descriptor, no longer closed by this object.
    int release();

private:
    int m_fd;
    struct stat m_stat;
};

/// What openForReading accepts besides a regular file.
enum class OpenAccepts {
    AnyButDirectory,  ///< pipes and devices too, opened as they are (a FIFO waits for its writer)
    RegularOnly,      ///< nothing else: opened without blocking on a FIFO, then refused
};

/// Opens `path` read-only (close-on-exec) and examines it. Messages do not name
/// the path: the caller adds it (Status::withContext).
///  - Io with the system's reason when it cannot be opened or examined;
///  - Io "is a directory" for a directory;
///  - with RegularOnly, InvalidData "is not a regular file (a device, FIFO or
///    socket): refused" for anything but a regular file.
Result<OpenedFile> openForReading(const std::string& path, OpenAccepts accepts);

}  // namespace octex::detail
