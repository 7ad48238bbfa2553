// The list of temporary output files not yet renamed or removed, which a signal
// handler removes (internal to the formats library; see output_file.h).
#pragma once

#include <string>

namespace octex::pending_temporaries {

/// One listed path.
struct Entry;

/// Lists `path` (before the file is created, so that no moment exists where
/// the file is there and not listed). Thread-safe.
Entry* add(const std::string& path);

/// Takes `entry` off the list (after the file was renamed or removed). Thread-safe.
void remove(Entry* entry);

/// Unlinks every listed path. Async-signal-safe.
void unlinkAll() noexcept;

}  // namespace octex::pending_temporaries
