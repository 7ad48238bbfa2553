// Parts of a glTF scene: their names, their layout, the move into texture space, the metadata member.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "octex/parts.h"
#include "octex/texture_parts.h"

namespace octex {

const char* toString(PartGrouping by) {
    switch (by) {
        case PartGrouping::None: return "none";
        case PartGrouping::Material: return "material";
        case PartGrouping::Mesh: return "mesh";
        case PartGrouping::Node: return "node";
    }
    return "none";
}

Result<PartGrouping> parsePartGrouping(const std::string& name) {
    for (PartGrouping by : {PartGrouping::None, PartGrouping::Material, PartGrouping::Mesh, PartGrouping::Node})
        if (name == toString(by)) return by;
    return invalidArgument("parts grouping '" + name + "': expected none, material, mesh or node");
}

namespace {

// Names by index: the name where it is non-empty and no other index has it,
// else "<kind> <index>".
std::map<int, std::string> uniqueNames(const std::map<int, std::string>& named, const char* kind) {
    std::map<std::string, int> uses;
    for (const auto& [index, name] : named) ++uses[name];
    std::map<int, std::string> out;
    for (const auto& [index, name] : named)
        out[index] = !name.empty() && uses[name] == 1 ? name : std::string(kind) + " " + std::to_string(index);
    return out;
}

}  // namespace

std::vector<std::string> partNames(const GltfScene& scene, PartGrouping by) {
    std::vector<std::string> names(scene.primitives.size());
    if (by == PartGrouping::None) return names;
    std::map<int, std::string> named;
    if (by == PartGrouping::Material) {
        for (size_t m = 0; m < scene.materials.size(); ++m) named[int(m)] = scene.materials[m].name;
    } else {
        for (const GltfPrimitive& p : scene.primitives)
            named[by == PartGrouping::Mesh ? p.meshIndex : p.node] = by == PartGrouping::Mesh ? p.meshName : p.nodeName;
    }
    const std::map<int, std::string> unique = uniqueNames(named, toString(by));
    for (size_t n = 0; n < names.size(); ++n) {
        const GltfPrimitive& p = scene.primitives[n];
        const int index = by == PartGrouping::Material ? p.material : by == PartGrouping::Mesh ? p.meshIndex : p.node;
        names[n] = index < 0 ? "default " + std::string(toString(by)) : unique.at(index);
    }
    return names;
}

TextureParts planParts(const GltfScene& scene, PartGrouping by, double gap, int gapCells) {
    TextureParts out;
    out.by = by;
    if (by == PartGrouping::None) return out;
    out.gapCells = gapCells;
    const std::vector<std::string> names = partNames(scene, by);
    std::map<std::string, size_t> index;
    std::vector<Aabb> boxes;
    for (size_t n = 0; n < names.size(); ++n) {
        auto [at, added] = index.emplace(names[n], boxes.size());
        if (added) {
            boxes.emplace_back();
            out.parts.push_back({names[n], {0.0, 0.0, 0.0}});
        }
        for (const auto& v : scene.primitives[n].mesh.positions) boxes[at->second].extend({v[0], v[1], v[2]});
    }
    const std::vector<std::array<double, 3>> translations = layoutParts(boxes, gap);
    for (size_t p = 0; p < out.parts.size(); ++p) out.parts[p].translation = translations[p];
    return out;
}

Result<std::vector<std::array<double, 3>>> primitiveTranslations(const GltfScene& scene, const TextureParts& parts) {
    std::vector<std::array<double, 3>> out(scene.primitives.size(), std::array<double, 3>{0.0, 0.0, 0.0});
    if (parts.by == PartGrouping::None) return out;
    std::map<std::string, std::array<double, 3>> translation;
    for (const TexturePart& p : parts.parts) translation[p.name] = p.translation;
    const std::vector<std::string> names = partNames(scene, parts.by);
    for (size_t n = 0; n < names.size(); ++n) {
        const auto found = translation.find(names[n]);
        if (found == translation.end()) {
            std::string known;
            for (size_t p = 0; p < parts.parts.size() && p < 8; ++p)
                known += (p ? ", '" : "'") + parts.parts[p].name + "'";
            if (parts.parts.size() > 8) known += ", …";
            return invalidData("the model's " + std::string(toString(parts.by)) + " '" + names[n] +
                               "' is not one of the texture's parts (" + known +
                               "): the texture was made for another model, or its parts were renamed");
        }
        out[n] = found->second;
    }
    return out;
}

Status applyParts(GltfScene& scene, const TextureParts& parts) {
    if (parts.by == PartGrouping::None) return Status::ok();
    using Translations = std::vector<std::array<double, 3>>;
    OCTEX_ASSIGN_OR_RETURN(const Translations translations, primitiveTranslations(scene, parts));
    Aabb bounds;
    for (size_t n = 0; n < translations.size(); ++n) {
        GltfPrimitive& p = scene.primitives[n];
        if (p.posedPositions.empty()) {
            p.posedPositions = p.mesh.positions;
            p.posedNormals = p.mesh.normals;
        }
        const std::array<double, 3>& t = translations[n];
        for (auto& v : p.mesh.positions) {
            for (size_t a = 0; a < 3; ++a) v[a] = float(double(v[a]) + t[a]);
            bounds.extend({v[0], v[1], v[2]});
        }
    }
    scene.bounds = bounds;
    return Status::ok();
}

std::string partsToJson(const TextureParts& parts) {
    if (parts.by == PartGrouping::None) return "null";
    nlohmann::json list = nlohmann::json::array();
    for (const TexturePart& p : parts.parts)
        list.push_back({{"name", p.name}, {"translation", {p.translation[0], p.translation[1], p.translation[2]}}});
    const nlohmann::json j = {
        {"by", toString(parts.by)}, {"gap_cells", parts.gapCells}, {"list", list}, {"version", kTexturePartsVersion}};
    return j.dump();
}

Result<TextureParts> partsFromMetadata(const std::string& metadataJson) {
    const nlohmann::json meta = nlohmann::json::parse(metadataJson, nullptr, false);
    if (!meta.is_object()) return invalidData("metadata: not a JSON object");
    TextureParts out;
    const auto member = meta.find("parts");
    if (member == meta.end() || member->is_null()) return out;
    const nlohmann::json& j = *member;
    const auto bad = [](const std::string& what) { return invalidData("metadata: parts: " + what); };
    if (!j.is_object()) return bad("not an object");
    const auto version = j.find("version");
    if (version == j.end() || !version->is_number_integer()) return bad("no integer \"version\"");
    if (version->get<int64_t>() != kTexturePartsVersion)
        return bad("version " + version->dump() + ": this octex reads version " + std::to_string(kTexturePartsVersion));
    const auto by = j.find("by");
    if (by == j.end() || !by->is_string()) return bad("no \"by\" string");
    Result<PartGrouping> grouping = parsePartGrouping(by->get<std::string>());
    if (!grouping || *grouping == PartGrouping::None) return bad("\"by\" is not material, mesh or node");
    out.by = *grouping;
    const auto gap = j.find("gap_cells");
    if (gap != j.end() && gap->is_number_integer())
        out.gapCells = int(std::clamp<int64_t>(gap->get<int64_t>(), 0, 1 << 20));
    const auto list = j.find("list");
    if (list == j.end() || !list->is_array()) return bad("no \"list\" array");
    std::set<std::string> seen;
    for (const nlohmann::json& p : *list) {
        const auto name = p.is_object() ? p.find("name") : p.end();
        const auto t = p.is_object() ? p.find("translation") : p.end();
        if (!p.is_object() || name == p.end() || !name->is_string() || t == p.end() || !t->is_array() || t->size() != 3)
            return bad("a part is not {\"name\": string, \"translation\": [x, y, z]}");
        TexturePart part;
        part.name = name->get<std::string>();
        for (size_t a = 0; a < 3; ++a) {
            if (!(*t)[a].is_number() || !std::isfinite((*t)[a].get<double>()))
                return bad("part '" + part.name + "': a translation that is not a finite number");
            part.translation[a] = (*t)[a].get<double>();
        }
        if (!seen.insert(part.name).second) return bad("part '" + part.name + "' appears twice");
        out.parts.push_back(part);
    }
    return out;
}

}  // namespace octex
