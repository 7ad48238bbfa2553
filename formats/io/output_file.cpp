// OutputFile: symbolic links followed, devices and FIFOs written directly,
// everything else through a listed temporary renamed into place.
#include "octex/output_file.h"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "octex/file_mode.h"
#include "pending_temporaries.h"

namespace octex {
namespace {

constexpr int kMaxSymlinkHops = 40;    // as the kernel's own limit
constexpr size_t kMaxNameBytes = 255;  // NAME_MAX on every Linux file system

Status systemError(const std::string& path, const std::string& what, int err) {
    return ioError(path + ": " + what + ": " + std::strerror(err));
}

std::string folderOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string baseOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// `path` with every symbolic link followed to what it finally names (which
/// may not exist yet: a dangling link names the file to create). A link to a
/// device, FIFO or socket is kept as it is: open() follows it, and the kernel's
/// own links (/dev/stdout to "pipe:[N]") have no path to follow.
Result<std::string> followLinks(const std::string& path) {
    std::string current = path;
    for (int hop = 0; hop < kMaxSymlinkHops; ++hop) {
        struct stat st;
        if (::lstat(current.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return current;
        struct stat named;
        if (::stat(current.c_str(), &named) == 0 && !S_ISREG(named.st_mode) && !S_ISDIR(named.st_mode)) return current;
        std::vector<char> target(size_t(st.st_size > 0 ? st.st_size : PATH_MAX) + 1);
        const ssize_t n = ::readlink(current.c_str(), target.data(), target.size() - 1);
        if (n < 0) return systemError(path, "cannot read the symbolic link", errno);
        const std::string link(target.data(), size_t(n));
        current = !link.empty() && link[0] == '/' ? link : folderOf(current) + link;
    }
    return systemError(path, "cannot follow the symbolic link", ELOOP);
}

/// Six characters for a temporary's name, different on every call.
std::string uniqueSuffix() {
    static std::atomic<uint64_t> counter{0};
    static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    uint64_t x = uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                 (counter.fetch_add(1) * 0x9E3779B97F4A7C15ull);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 29;
    std::string s(6, 'a');
    for (char& c : s) {
        c = kChars[x % 62];
        x /= 62;
    }
    return s;
}

/// `.NAME.tmp.PID.XXXXXX` beside `target`, NAME cut (on a UTF-8 character
/// boundary) so the name fits in kMaxNameBytes.
std::string temporaryName(const std::string& target) {
    const std::string tail = ".tmp." + std::to_string(long(::getpid())) + "." + uniqueSuffix();
    std::string base = baseOf(target);
    const size_t room = kMaxNameBytes - 1 - tail.size();
    if (base.size() > room) {
        size_t cut = room;
        while (cut > 0 && (static_cast<unsigned char>(base[cut]) & 0xC0) == 0x80) --cut;
        base.resize(cut);
    }
    return folderOf(target) + "." + base + tail;
}

}  // namespace

std::optional<FileIdentity> regularFileIdentity(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
    return FileIdentity{st.st_dev, st.st_ino};
}

std::optional<FileIdentity> regularFileIdentity(int fd) {
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
    return FileIdentity{st.st_dev, st.st_ino};
}

Result<std::unique_ptr<OutputFile>> OutputFile::create(const std::string& path) {
    if (path.empty()) return invalidArgument("an output path is empty");
    OCTEX_ASSIGN_OR_RETURN(const std::string target, followLinks(path));
    if (baseOf(target).empty()) return ioError(path + ": is a directory");

    struct stat st;
    const bool exists = ::stat(target.c_str(), &st) == 0;
    std::optional<FileIdentity> existing;
    if (exists && S_ISREG(st.st_mode)) existing = FileIdentity{st.st_dev, st.st_ino};
    if (exists && S_ISDIR(st.st_mode)) return ioError(path + ": is a directory");
    if (exists && !S_ISREG(st.st_mode)) {
        // A device, FIFO or socket: written in place (a FIFO blocks here until it has a reader).
        const int fd = ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) return systemError(path, "cannot open", errno);
        std::FILE* file = ::fdopen(fd, "wb");
        if (!file) {
            const int err = errno;
            ::close(fd);
            return systemError(path, "cannot open", err);
        }
        return std::unique_ptr<OutputFile>(new OutputFile(file, path, target, "", nullptr, existing));
    }

    const mode_t mode = newFileMode();
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::string temporary = temporaryName(target);
        // Listed before it exists: a signal at any moment finds it.
        pending_temporaries::Entry* pending = pending_temporaries::add(temporary);
        const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
        if (fd < 0) {
            const int err = errno;
            pending_temporaries::remove(pending);
            if (err == EEXIST) continue;
            return systemError(path, "cannot create a temporary file", err);
        }
        std::FILE* file = nullptr;
        if (::fchmod(fd, mode) != 0 || !(file = ::fdopen(fd, "wb"))) {
            const int err = errno;
            ::close(fd);
            ::unlink(temporary.c_str());
            pending_temporaries::remove(pending);
            return systemError(path, "cannot create a temporary file", err);
        }
        return std::unique_ptr<OutputFile>(new OutputFile(file, path, target, temporary, pending, existing));
    }
    return systemError(path, "cannot create a temporary file", EEXIST);
}

OutputFile::OutputFile(std::FILE* file, std::string name, std::string target, std::string temporary,
                       pending_temporaries::Entry* pending, std::optional<FileIdentity> existing)
    : m_file(file),
      m_name(std::move(name)),
      m_target(std::move(target)),
      m_temporary(std::move(temporary)),
      m_pending(pending),
      m_existing(existing) {}

OutputFile::~OutputFile() {
    if (m_state != State::Committed) discard();
}

Status OutputFile::write(const void* data, size_t n) {
    if (m_state != State::Open) return Status(Errc::Internal, m_name + ": written after it was closed");
    if (n && std::fwrite(data, 1, n, m_file) != n) {
        const Status failed = systemError(m_name, "write failed", errno);
        discard();
        return failed;
    }
    m_written += n;
    return Status::ok();
}

Status OutputFile::flush() {
    if (m_state != State::Open) return Status::ok();
    if (std::fflush(m_file) == 0) return Status::ok();
    const Status failed = systemError(m_name, "write failed", errno);
    discard();
    return failed;
}

Status OutputFile::closeFile() {
    errno = 0;
    const bool flushed = std::fflush(m_file) == 0 && !std::ferror(m_file);
    const int flushErr = errno;
    const bool closed = std::fclose(m_file) == 0;
    const int closeErr = errno;
    m_file = nullptr;
    if (!flushed) return systemError(m_name, "write failed", flushErr ? flushErr : EIO);
    if (!closed) return systemError(m_name, "write failed", closeErr ? closeErr : EIO);
    return Status::ok();
}

Status OutputFile::finish() {
    if (m_state == State::Finished || m_state == State::Committed) return Status::ok();
    if (m_state == State::Discarded) return Status(Errc::Internal, m_name + ": finished after it was discarded");
    const Status closed = closeFile();
    if (!closed) {
        discard();
        return closed;
    }
    m_state = State::Finished;
    return Status::ok();
}

Status OutputFile::commit() {
    if (m_state == State::Committed) return Status::ok();
    OCTEX_RETURN_IF_ERROR(finish());
    if (!m_temporary.empty() && std::rename(m_temporary.c_str(), m_target.c_str()) != 0) {
        const Status failed = systemError(m_name, "cannot rename the temporary file into place", errno);
        discard();
        return failed;
    }
    pending_temporaries::remove(m_pending);
    m_state = State::Committed;
    return Status::ok();
}

void OutputFile::discard() {
    if (m_state == State::Discarded || m_state == State::Committed) return;
    if (m_file) std::fclose(m_file);
    m_file = nullptr;
    if (!m_temporary.empty()) ::unlink(m_temporary.c_str());
    pending_temporaries::remove(m_pending);
    m_state = State::Discarded;
}

Status writeFileAtomically(const std::string& path, const void* data, size_t n) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OutputFile> out, OutputFile::create(path));
    OCTEX_RETURN_IF_ERROR(out->write(data, n));
    return out->commit();
}

void removeTemporaryOutputs() noexcept { pending_temporaries::unlinkAll(); }

}  // namespace octex
