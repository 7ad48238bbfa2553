// Private to cli/common: opening an input path as an owned stream.
#pragma once

#include <memory>
#include <string>

#include "octex/status.h"
#include "octex/stream.h"

namespace octex::cli::detail {

/// Opens `path` for reading, named by its path in messages. Io naming the path
/// and the system's reason when it cannot be opened or is a directory.
Result<std::unique_ptr<InputStream>> openInputFile(const std::string& path);

}  // namespace octex::cli::detail
