// createTemporaryBeside / renameOver: mkstemp in the output's directory, chmod to the new-file mode.
#include "temporary_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "octex/file_mode.h"

namespace octex {

Result<TemporaryFile> createTemporaryBeside(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return ioError(path + ": is a directory");
    const size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    const std::string pattern = dir + "." + base + ".tmp." + std::to_string(static_cast<long>(::getpid())) + ".XXXXXX";
    std::vector<char> temp(pattern.begin(), pattern.end());
    temp.push_back('\0');
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) return ioError(path + ": cannot create a temporary file: " + std::strerror(errno));
    if (::fchmod(fd, newFileMode()) != 0) {
        const int err = errno;
        ::close(fd);
        ::unlink(temp.data());
        return ioError(path + ": cannot create a temporary file: " + std::strerror(err));
    }
    return TemporaryFile{fd, temp.data()};
}

Status renameOver(const std::string& temporary, const std::string& path) {
    if (std::rename(temporary.c_str(), path.c_str()) == 0) return Status::ok();
    const int err = errno;
    ::unlink(temporary.c_str());
    return ioError(path + ": cannot rename the temporary file: " + std::strerror(err));
}

}  // namespace octex
