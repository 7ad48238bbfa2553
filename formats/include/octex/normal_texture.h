// The "normal" metadata member (formats/oct/SPEC.md §4.4): which textures hold
// biased unit normals in texture space (lib/include/octex/normal_map.h).
#pragma once

#include <string>

#include "octex/channels.h"
#include "octex/status.h"

namespace octex {

/// The version of the "normal" metadata member this octex writes and reads.
inline constexpr int kNormalTextureVersion = 1;

/// The member's value as canonical JSON text, for the caller to insert as
/// "normal" in a metadata object.
std::string normalMemberJson();

/// The layout a normal texture of that sample type has: 3 `data` channels,
/// role `other`, no alpha.
ChannelLayout normalTextureLayout(SampleType type);

/// Whether a texture's metadata JSON (an object) marks it a normal texture.
/// InvalidData when the member is malformed, of another encoding or of a
/// newer version, or the layout is not a normal texture's (3 channels, data,
/// no alpha; u8, u16 or f16).
Result<bool> isNormalTexture(const std::string& metadataJson, const ChannelLayout& layout);

}  // namespace octex
