// requireRegularFile: openForReading's refusals, for paths a library opens by name afterwards.
#include "regular_file.h"

#include "../io/open_for_reading.h"

namespace octex::detail {

Status requireRegularFile(const std::string& path) { return openForReading(path, OpenAccepts::RegularOnly).status(); }

}  // namespace octex::detail
