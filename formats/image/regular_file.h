// Refusing input paths that are not regular files. Private to formats.
//
// A device (/dev/zero), FIFO or socket named as a map or a buffer would make a
// reader block or read forever: every path octex reads by name from a model
// (the model itself, its buffers, its maps) and every image opened by name is
// checked here first.
#pragma once

#include <string>

#include "octex/status.h"

namespace octex::detail {

/// Ok when `path` names a regular file (symbolic links followed) that can be
/// opened for reading: the refusals of openForReading(RegularOnly).
///  - Io: it cannot be opened (the system's reason), or it is a directory (as
///    every tool reports a directory given as input).
///  - InvalidData: it is a device, FIFO or socket ("is not a regular file").
/// Messages do not name the path: the caller adds it (Status::withContext).
Status requireRegularFile(const std::string& path);

}  // namespace octex::detail
