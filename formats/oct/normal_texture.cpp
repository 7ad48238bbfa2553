// The "normal" metadata member (normal_texture.h).
#include "octex/normal_texture.h"

#include <nlohmann/json.hpp>

namespace octex {

std::string normalMemberJson() {
    return nlohmann::json{{"encoding", "biased"}, {"space", "texture"}, {"version", kNormalTextureVersion}}.dump();
}

ChannelLayout normalTextureLayout(SampleType type) { return {3, type, ColorSpace::Data, Role::Other, false}; }

Result<bool> isNormalTexture(const std::string& metadataJson, const ChannelLayout& layout) {
    const nlohmann::json meta = nlohmann::json::parse(metadataJson, nullptr, false);
    if (!meta.is_object()) return invalidData("metadata: not a JSON object");
    const auto member = meta.find("normal");
    if (member == meta.end() || member->is_null()) return false;
    const auto bad = [](const std::string& what) { return invalidData("metadata: normal: " + what); };
    if (!member->is_object()) return bad("not an object");
    const auto version = member->find("version");
    if (version == member->end() || !version->is_number_integer()) return bad("no integer \"version\"");
    if (version->get<int64_t>() != kNormalTextureVersion)
        return bad("version " + version->dump() + ": this octex reads version " +
                   std::to_string(kNormalTextureVersion));
    const auto encoding = member->find("encoding");
    if (encoding == member->end() || *encoding != "biased") return bad("\"encoding\" is not \"biased\"");
    const auto space = member->find("space");
    if (space == member->end() || *space != "texture") return bad("\"space\" is not \"texture\"");
    if (layout.channels != 3 || layout.space != ColorSpace::Data || layout.hasAlpha || layout.type == SampleType::F32)
        return bad("the layout is not 3 data channels of u8, u16 or f16 without alpha");
    return true;
}

}  // namespace octex
