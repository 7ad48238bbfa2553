// A temporary file beside an output, renamed over it when complete (internal):
// a failed write leaves no partial file under the real name.
#pragma once

#include <string>

#include "octex/status.h"

namespace octex {

struct TemporaryFile {
    int fd = -1;       ///< open for writing, mode newFileMode()
    std::string path;  ///< ".NAME.tmp.PID.XXXXXX" in the output's directory
};

/// Creates the temporary for `path`. Io naming `path` when it is a directory
/// or the temporary cannot be created.
Result<TemporaryFile> createTemporaryBeside(const std::string& path);

/// Renames `temporary` (closed) over `path`; on failure removes it. Io naming `path`.
Status renameOver(const std::string& temporary, const std::string& path);

}  // namespace octex
