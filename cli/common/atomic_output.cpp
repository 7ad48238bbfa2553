// Temporary-file-and-rename outputs.
#include "octex_cli/atomic_output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "octex/file_mode.h"

namespace octex::cli {
namespace {


Status systemError(const std::string& path, const char* what, int err) {
    return ioError(path + ": " + what + std::strerror(err));
}

}  // namespace

Result<std::unique_ptr<AtomicOutput>> AtomicOutput::create(const std::string& path) {
    struct stat st;
    const std::size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    // Fail now rather than after all the work, when the rename would.
    if (base.empty() || (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)))
        return ioError(path + ": is a directory");

    const std::string pattern =
        dir + "." + base + ".tmp." + std::to_string(static_cast<long>(::getpid())) + ".XXXXXX";
    std::vector<char> temp(pattern.begin(), pattern.end());
    temp.push_back('\0');
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) return systemError(path, "cannot create a temporary file: ", errno);
    std::FILE* file = nullptr;
    if (::fchmod(fd, newFileMode()) != 0 || !(file = ::fdopen(fd, "wb"))) {
        const int err = errno;
        ::close(fd);
        ::unlink(temp.data());
        return systemError(path, "cannot create a temporary file: ", err);
    }
    return std::unique_ptr<AtomicOutput>(new AtomicOutput(file, path, temp.data()));
}

std::unique_ptr<AtomicOutput> AtomicOutput::toStdout() {
    return std::unique_ptr<AtomicOutput>(new AtomicOutput(stdout, "<stdout>", ""));
}

AtomicOutput::AtomicOutput(std::FILE* file, std::string name, std::string tempPath)
    : m_file(file),
      m_name(std::move(name)),
      m_tempPath(std::move(tempPath)),
      m_stream(file, m_name) {}

AtomicOutput::~AtomicOutput() {
    if (m_state == State::Open) discard();
}

Status AtomicOutput::write(const void* data, size_t n) {
    if (m_state != State::Open) return notOpen();
    return m_stream.write(data, n);
}

Status AtomicOutput::flush() {
    if (m_state != State::Open) return notOpen();
    return m_stream.flush();
}

Status AtomicOutput::commit() {
    if (m_state == State::Committed) return Status::ok();
    if (m_state == State::Discarded) return notOpen();
    if (m_tempPath.empty()) {
        OCTEX_RETURN_IF_ERROR(m_stream.flush());
        m_state = State::Committed;
        return Status::ok();
    }
    Status status = m_stream.flush();
    if (status.isOk()) {
        const int closed = std::fclose(m_file);
        m_file = nullptr;
        if (closed != 0) status = systemError(m_name, "write failed: ", errno);
    }
    if (status.isOk() && std::rename(m_tempPath.c_str(), m_name.c_str()) != 0)
        status = systemError(m_name, "cannot rename the temporary file into place: ", errno);
    if (!status.isOk()) {
        discard();
        return status;
    }
    m_state = State::Committed;
    return Status::ok();
}

Status AtomicOutput::notOpen() const {
    return Status(Errc::Internal, m_name + ": used after commit()");
}

void AtomicOutput::discard() {
    m_state = State::Discarded;
    if (m_tempPath.empty()) return;  // stdout: nothing to take back
    if (m_file) std::fclose(m_file);
    m_file = nullptr;
    ::unlink(m_tempPath.c_str());
}

}  // namespace octex::cli
