#include "regular_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace octex::detail {

Status requireRegularFile(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return ioError(std::string("cannot open: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) return ioError("is a directory");
    if (!S_ISREG(st.st_mode))
        return invalidData("is not a regular file (a device, FIFO or socket): refused");
    return Status::ok();
}

}  // namespace octex::detail
