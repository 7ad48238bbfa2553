// The permissions a new output file gets: what open(2) would give it (0666 less the umask).
#pragma once

#include <sys/types.h>

namespace octex {

/// 0666 & ~umask. Outputs written through a temporary file (mkstemp makes it
/// 0600) are chmod-ed to this before they are renamed into place. The umask is
/// read once, on the first call: call it before starting worker threads.
mode_t newFileMode();

}  // namespace octex
