// Canonical metadata JSON: sorted keys, compact, the layout member derived from the header.
#include "oct_metadata.h"

#include "../io/json_nesting.h"

#include <nlohmann/json.hpp>

namespace octex {

namespace {

// nlohmann's parser and dump() recurse per level: refuse deep nesting before parsing.
constexpr int kMaxNesting = 64;

nlohmann::json layoutJson(const ChannelLayout& l) {
    return {{"channels", l.channels},
            {"sample_type", toString(l.type)},
            {"colour_space", toString(l.space)},
            {"role", toString(l.role)},
            {"alpha", l.hasAlpha}};
}
}  // namespace

// SPEC §4.2: the canonical form; SPEC §4.3: the "layout" member.
Result<std::string> canonicalOctMetadata(const std::string& metadata, const ChannelLayout& layout) {
    if (jsonNestsDeeperThan(metadata, kMaxNesting))
        return invalidArgument("metadata nests deeper than " + std::to_string(kMaxNesting) + " levels");
    nlohmann::json j = nlohmann::json::parse(metadata.empty() ? "{}" : metadata, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return invalidArgument("metadata is not a JSON object");
    j["layout"] = layoutJson(layout);
    try {
        return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
    } catch (const nlohmann::json::exception&) {
        return invalidArgument("metadata holds a string that is not UTF-8");
    }
}

// SPEC §7 V28: nesting, JSON, an object with a "layout"; V29: the layout agrees (SPEC §4.3).
Status checkOctMetadata(const std::string& metadata, const ChannelLayout& layout) {
    if (jsonNestsDeeperThan(metadata, kMaxNesting))
        return invalidData("metadata nests deeper than " + std::to_string(kMaxNesting) + " levels");
    const nlohmann::json j = nlohmann::json::parse(metadata, nullptr, false);
    if (j.is_discarded()) return invalidData("metadata is not valid JSON");
    if (!j.is_object()) return invalidData("metadata is not a JSON object");
    const auto it = j.find("layout");
    if (it == j.end()) return invalidData("metadata has no \"layout\" member");
    if (*it != layoutJson(layout)) return invalidData("metadata \"layout\" disagrees with the header");
    return Status::ok();
}

}  // namespace octex
