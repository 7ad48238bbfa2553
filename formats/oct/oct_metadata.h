// The metadata block of .oct (and .octr) files: canonical JSON (internal).
#pragma once

#include <string>

#include "octex/channels.h"
#include "octex/status.h"

namespace octex {

/// `metadata` (a JSON object) as compact JSON with sorted keys, its "layout"
/// member set from `layout` (SPEC.md §4). InvalidArgument when not an object.
Result<std::string> canonicalOctMetadata(const std::string& metadata, const ChannelLayout& layout);

/// Checks stored metadata: a JSON object whose "layout" member agrees with the
/// header's layout. InvalidData naming the fault otherwise.
Status checkOctMetadata(const std::string& metadata, const ChannelLayout& layout);

}  // namespace octex
