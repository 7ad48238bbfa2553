// newFileMode: the umask can only be read by setting it, so it is read once.
#include "octex/file_mode.h"

#include <sys/stat.h>

namespace octex {

mode_t newFileMode() {
    static const mode_t mode = [] {
        const mode_t mask = ::umask(0);
        ::umask(mask);
        return mode_t(0666 & ~mask);
    }();
    return mode;
}

}  // namespace octex
