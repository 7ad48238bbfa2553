// The pass over a glTF's JSON before tinygltf parses it (see gltf_validate.h).
#include "gltf_validate.h"

#include "../io/json_nesting.h"
#include "../io/little_endian.h"

#include "gltf_uri.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string_view>

namespace octex::gltf_detail {
namespace {

using json = nlohmann::json;

constexpr int64_t kMaxIndex = 2147483647;         // indices and sizes tinygltf holds in an int
constexpr int64_t kMaxOffset = int64_t(1) << 53;  // byte offsets and lengths: JSON's exact integers
constexpr int64_t kMaxCount = int64_t(1) << 32;   // accessor element counts

// ---- the container ------------------------------------------------------

/// The JSON text of a .gltf (the whole file) or of a .glb (its JSON chunk).
Result<std::string_view> jsonText(const std::vector<unsigned char>& file) {
    const char* text = reinterpret_cast<const char*>(file.data());
    if (file.size() < 4 || std::memcmp(file.data(), "glTF", 4) != 0) return std::string_view(text, file.size());
    if (file.size() < 20) return invalidData("GLB: the file ends inside its 20-byte header");
    const uint32_t version = le::get<uint32_t>(file.data() + 4);
    if (version != 2) return invalidData("GLB: container version " + std::to_string(version) + " is not 2");
    const uint32_t length = le::get<uint32_t>(file.data() + 8);
    if (length > file.size() || length < 20)
        return invalidData("GLB: the header's length " + std::to_string(length) + " does not fit the file's " +
                           std::to_string(file.size()) + " bytes");
    const uint32_t chunkLength = le::get<uint32_t>(file.data() + 12);
    if (std::memcmp(file.data() + 16, "JSON", 4) != 0) return invalidData("GLB: the first chunk is not JSON");
    if (chunkLength > length - 20) return invalidData("GLB: the JSON chunk ends past the file's length");
    return std::string_view(text + 20, chunkLength);
}

/// InvalidData when arrays and objects nest deeper than kMaxJsonNesting.
Status checkNesting(std::string_view text) {
    if (!jsonNestsDeeperThan(text, kMaxJsonNesting)) return Status::ok();
    return invalidData("the JSON nests arrays and objects deeper than " + std::to_string(kMaxJsonNesting) + " levels");
}

// ---- fields ---------------------------------------------------------------

std::string field(const std::string& at, const char* key) { return at.empty() ? key : at + "." + key; }
std::string item(const std::string& at, size_t i) { return at + "[" + std::to_string(i) + "]"; }

/// A value as the file spells it, shortened for a message.
std::string shown(const json& v) {
    std::string s = v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

bool isWhole(const json& v, int64_t lo, int64_t hi) {
    if (v.is_number_unsigned()) {
        const uint64_t u = v.get<uint64_t>();
        return u <= uint64_t(hi) && (lo <= 0 || u >= uint64_t(lo));
    }
    if (v.is_number_integer()) return v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
    if (v.is_number_float()) {
        const double d = v.get<double>();
        return std::isfinite(d) && std::floor(d) == d && d >= double(lo) && d <= double(hi);
    }
    return false;
}

Status whole(const json& o, const char* key, const std::string& at, int64_t lo, int64_t hi, bool required,
             const char* what) {
    const auto it = o.find(key);
    if (it == o.end()) return required ? invalidData(field(at, key) + ": missing") : Status::ok();
    if (isWhole(*it, lo, hi)) return Status::ok();
    return invalidData(field(at, key) + ": " + shown(*it) + " is not " + what);
}

Status index(const json& o, const char* key, const std::string& at, bool required = false) {
    return whole(o, key, at, 0, kMaxIndex, required, "an index (a whole number 0..2147483647)");
}
Status offset(const json& o, const char* key, const std::string& at) {
    return whole(o, key, at, 0, kMaxOffset, false, "a byte offset (a whole number >= 0)");
}

Status oneOf(const json& o, const char* key, const std::string& at, std::initializer_list<int64_t> values,
             bool required = false) {
    const auto it = o.find(key);
    if (it == o.end()) return required ? invalidData(field(at, key) + ": missing") : Status::ok();
    for (const int64_t v : values)
        if (isWhole(*it, v, v)) return Status::ok();
    std::string list;
    for (const int64_t v : values) list += (list.empty() ? "" : ", ") + std::to_string(v);
    return invalidData(field(at, key) + ": " + shown(*it) + " is not a glTF 2.0 value (" + list + ")");
}

Status stringOneOf(const json& o, const char* key, const std::string& at, std::initializer_list<const char*> values) {
    const auto it = o.find(key);
    if (it == o.end()) return invalidData(field(at, key) + ": missing");
    if (it->is_string())
        for (const char* v : values)
            if (it->get<std::string>() == v) return Status::ok();
    std::string list;
    for (const char* v : values) list += (list.empty() ? "" : ", ") + std::string(v);
    return invalidData(field(at, key) + ": " + shown(*it) + " is not a glTF 2.0 value (" + list + ")");
}

Status number(const json& o, const char* key, const std::string& at) {
    const auto it = o.find(key);
    if (it == o.end() || it->is_number()) return Status::ok();
    return invalidData(field(at, key) + ": " + shown(*it) + " is not a number");
}

/// An array of numbers: of exactly `n` when n > 0, of any length otherwise.
Status numbers(const json& o, const char* key, const std::string& at, size_t n = 0) {
    const auto it = o.find(key);
    if (it == o.end()) return Status::ok();
    bool ok = it->is_array() && (n == 0 || it->size() == n);
    if (ok)
        for (const json& e : *it) ok = ok && e.is_number();
    if (ok) return Status::ok();
    return invalidData(field(at, key) + ": " + shown(*it) + " is not an array of " +
                       (n ? std::to_string(n) + " numbers" : std::string("numbers")));
}

Status indices(const json& o, const char* key, const std::string& at, bool required = false) {
    const auto it = o.find(key);
    if (it == o.end()) return required ? invalidData(field(at, key) + ": missing") : Status::ok();
    if (!it->is_array()) return invalidData(field(at, key) + ": " + shown(*it) + " is not an array of indices");
    for (size_t i = 0; i < it->size(); ++i)
        if (!isWhole((*it)[i], 0, kMaxIndex))
            return invalidData(item(field(at, key), i) + ": " + shown((*it)[i]) +
                               " is not an index (a whole number 0..2147483647)");
    return Status::ok();
}

Status typed(const json& o, const char* key, const std::string& at, bool (json::*is)() const noexcept,
             const char* what) {
    const auto it = o.find(key);
    if (it == o.end() || ((*it).*is)()) return Status::ok();
    return invalidData(field(at, key) + ": " + shown(*it) + " is not " + what);
}
Status string(const json& o, const char* key, const std::string& at) {
    return typed(o, key, at, &json::is_string, "a string");
}
Status boolean(const json& o, const char* key, const std::string& at) {
    return typed(o, key, at, &json::is_boolean, "true or false");
}

/// `check(element, path)` for each object of the array `o[key]` (absent: none).
template <typename Check>
Status eachObject(const json& o, const char* key, const std::string& at, Check check, bool required = false) {
    const auto it = o.find(key);
    if (it == o.end()) return required ? invalidData(field(at, key) + ": missing") : Status::ok();
    if (!it->is_array()) return invalidData(field(at, key) + ": " + shown(*it) + " is not an array");
    for (size_t i = 0; i < it->size(); ++i) {
        const std::string where = item(field(at, key), i);
        if (!(*it)[i].is_object()) return invalidData(where + ": " + shown((*it)[i]) + " is not an object");
        OCTEX_RETURN_IF_ERROR(check((*it)[i], where));
    }
    return Status::ok();
}

/// `check(object, path)` for the object `o[key]` (absent: nothing).
template <typename Check>
Status object(const json& o, const char* key, const std::string& at, Check check, bool required = false) {
    const auto it = o.find(key);
    if (it == o.end()) return required ? invalidData(field(at, key) + ": missing") : Status::ok();
    if (!it->is_object()) return invalidData(field(at, key) + ": " + shown(*it) + " is not an object");
    return check(*it, field(at, key));
}

/// Every value of the object `o[key]` an index (attributes, morph targets).
Status indexValues(const json& o, const std::string& at) {
    for (auto it = o.begin(); it != o.end(); ++it)
        if (!isWhole(*it, 0, kMaxIndex))
            return invalidData(at + "." + it.key() + ": " + shown(*it) +
                               " is not an index (a whole number 0..2147483647)");
    return Status::ok();
}

// ---- the glTF 2.0 objects ---------------------------------------------------

/// "MAJOR.MINOR" as two numbers, false when it is not that.
bool parseVersion(const json& v, int& major, int& minor) {
    if (!v.is_string()) return false;
    const std::string s = v.get<std::string>();
    const size_t dot = s.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() || dot > 4 || s.size() - dot > 5) return false;
    for (size_t i = 0; i < s.size(); ++i)
        if (i != dot && !std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    major = std::stoi(s.substr(0, dot));
    minor = std::stoi(s.substr(dot + 1));
    return true;
}

Status asset(const json& a, const std::string& at) {
    const auto v = a.find("version");
    if (v == a.end()) return invalidData(field(at, "version") + ": missing");
    int major = 0, minor = 0;
    if (!parseVersion(*v, major, minor) || major != 2)
        return invalidData(field(at, "version") + ": " + shown(*v) + " is not a glTF 2.x version");
    const auto m = a.find("minVersion");
    if (m != a.end() && (!parseVersion(*m, major, minor) || major != 2 || minor != 0))
        return invalidData(field(at, "minVersion") + ": " + shown(*m) +
                           " asks for more than glTF 2.0, which octex reads");
    return Status::ok();
}

Status extensionsRequired(const json& root) {
    const auto it = root.find("extensionsRequired");
    if (it == root.end()) return Status::ok();
    if (!it->is_array()) return invalidData("extensionsRequired: " + shown(*it) + " is not an array");
    for (size_t i = 0; i < it->size(); ++i) {
        const json& e = (*it)[i];
        bool known = false;
        for (const char* name : kImplementedExtensions)
            known = known || (e.is_string() && e.get<std::string>() == name);
        if (!known)
            return invalidData(item("extensionsRequired", i) + ": " + shown(e) +
                               " is not implemented by octex (only KHR_texture_transform and KHR_mesh_quantization)");
    }
    return Status::ok();
}

Status textureTransform(const json& x, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(numbers(x, "offset", at, 2));
    OCTEX_RETURN_IF_ERROR(numbers(x, "scale", at, 2));
    OCTEX_RETURN_IF_ERROR(number(x, "rotation", at));
    return index(x, "texCoord", at);
}

Status textureInfoExtensions(const json& e, const std::string& at) {
    return object(e, "KHR_texture_transform", at, textureTransform);
}

Status textureInfo(const json& t, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(t, "index", at, true));
    OCTEX_RETURN_IF_ERROR(index(t, "texCoord", at));
    OCTEX_RETURN_IF_ERROR(number(t, "scale", at));
    OCTEX_RETURN_IF_ERROR(number(t, "strength", at));
    return object(t, "extensions", at, textureInfoExtensions);
}

Status pbrMetallicRoughness(const json& p, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(numbers(p, "baseColorFactor", at, 4));
    OCTEX_RETURN_IF_ERROR(number(p, "metallicFactor", at));
    OCTEX_RETURN_IF_ERROR(number(p, "roughnessFactor", at));
    OCTEX_RETURN_IF_ERROR(object(p, "baseColorTexture", at, textureInfo));
    return object(p, "metallicRoughnessTexture", at, textureInfo);
}

Status material(const json& m, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(object(m, "pbrMetallicRoughness", at, pbrMetallicRoughness));
    OCTEX_RETURN_IF_ERROR(object(m, "normalTexture", at, textureInfo));
    OCTEX_RETURN_IF_ERROR(object(m, "occlusionTexture", at, textureInfo));
    OCTEX_RETURN_IF_ERROR(object(m, "emissiveTexture", at, textureInfo));
    OCTEX_RETURN_IF_ERROR(numbers(m, "emissiveFactor", at, 3));
    OCTEX_RETURN_IF_ERROR(number(m, "alphaCutoff", at));
    OCTEX_RETURN_IF_ERROR(string(m, "alphaMode", at));
    return boolean(m, "doubleSided", at);
}

Status node(const json& n, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(n, "camera", at));
    OCTEX_RETURN_IF_ERROR(index(n, "mesh", at));
    OCTEX_RETURN_IF_ERROR(index(n, "skin", at));
    OCTEX_RETURN_IF_ERROR(indices(n, "children", at));
    OCTEX_RETURN_IF_ERROR(numbers(n, "matrix", at, 16));
    OCTEX_RETURN_IF_ERROR(numbers(n, "translation", at, 3));
    OCTEX_RETURN_IF_ERROR(numbers(n, "rotation", at, 4));
    OCTEX_RETURN_IF_ERROR(numbers(n, "scale", at, 3));
    return numbers(n, "weights", at);
}

Status primitive(const json& p, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(object(p, "attributes", at, indexValues, true));
    OCTEX_RETURN_IF_ERROR(index(p, "indices", at));
    OCTEX_RETURN_IF_ERROR(index(p, "material", at));
    OCTEX_RETURN_IF_ERROR(oneOf(p, "mode", at, {0, 1, 2, 3, 4, 5, 6}));
    return eachObject(p, "targets", at, indexValues);
}

Status sparseIndices(const json& i, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(i, "bufferView", at, true));
    OCTEX_RETURN_IF_ERROR(offset(i, "byteOffset", at));
    return oneOf(i, "componentType", at, {5121, 5123, 5125}, true);
}

Status sparseValues(const json& v, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(v, "bufferView", at, true));
    return offset(v, "byteOffset", at);
}

Status sparse(const json& s, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(whole(s, "count", at, 1, kMaxCount, true, "a count (a whole number 1..2^32)"));
    OCTEX_RETURN_IF_ERROR(object(s, "indices", at, sparseIndices, true));
    return object(s, "values", at, sparseValues, true);
}

Status accessor(const json& a, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(a, "bufferView", at));
    OCTEX_RETURN_IF_ERROR(offset(a, "byteOffset", at));
    OCTEX_RETURN_IF_ERROR(oneOf(a, "componentType", at, {5120, 5121, 5122, 5123, 5125, 5126}, true));
    OCTEX_RETURN_IF_ERROR(boolean(a, "normalized", at));
    OCTEX_RETURN_IF_ERROR(whole(a, "count", at, 1, kMaxCount, true, "a count (a whole number 1..2^32)"));
    OCTEX_RETURN_IF_ERROR(stringOneOf(a, "type", at, {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}));
    OCTEX_RETURN_IF_ERROR(numbers(a, "min", at));
    OCTEX_RETURN_IF_ERROR(numbers(a, "max", at));
    return object(a, "sparse", at, sparse);
}

Status bufferView(const json& v, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(v, "buffer", at, true));
    OCTEX_RETURN_IF_ERROR(offset(v, "byteOffset", at));
    OCTEX_RETURN_IF_ERROR(whole(v, "byteLength", at, 1, kMaxOffset, true, "a byte length (a whole number >= 1)"));
    OCTEX_RETURN_IF_ERROR(whole(v, "byteStride", at, 4, 252, false, "a byte stride (a whole number 4..252)"));
    return oneOf(v, "target", at, {34962, 34963});
}

/// A buffer's or image's `uri`: a string, and unless allowed, inside the model's folder.
Status uri(const json& o, const std::string& at, bool allowOutsidePaths) {
    OCTEX_RETURN_IF_ERROR(string(o, "uri", at));
    const auto it = o.find("uri");
    if (it == o.end() || isDataUri(it->get<std::string>())) return Status::ok();
    const std::string decoded = percentDecode(it->get<std::string>());
    if (decoded.find('\0') != std::string::npos)
        return invalidData(field(at, "uri") + ": " + shown(*it) + " decodes to a path with a NUL byte");
    if (!allowOutsidePaths && leavesFolder(decoded))
        return invalidData(field(at, "uri") + ": " + shown(*it) +
                           " names a file outside the model's folder (--allow-outside-paths allows it)");
    return Status::ok();
}

Status channelTarget(const json& t, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(t, "node", at));
    return string(t, "path", at);
}

Status channel(const json& c, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(c, "sampler", at, true));
    return object(c, "target", at, channelTarget, true);
}

Status animationSampler(const json& s, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(s, "input", at, true));
    OCTEX_RETURN_IF_ERROR(index(s, "output", at, true));
    return string(s, "interpolation", at);
}

Status animation(const json& a, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(eachObject(a, "channels", at, channel));
    return eachObject(a, "samplers", at, animationSampler);
}

Status perspective(const json& p, const std::string& at) {
    for (const char* key : {"yfov", "znear", "zfar", "aspectRatio"}) OCTEX_RETURN_IF_ERROR(number(p, key, at));
    return Status::ok();
}

Status orthographic(const json& o, const std::string& at) {
    for (const char* key : {"xmag", "ymag", "znear", "zfar"}) OCTEX_RETURN_IF_ERROR(number(o, key, at));
    return Status::ok();
}

Status camera(const json& c, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(string(c, "type", at));
    OCTEX_RETURN_IF_ERROR(object(c, "perspective", at, perspective));
    return object(c, "orthographic", at, orthographic);
}

Status scene(const json& s, const std::string& at) { return indices(s, "nodes", at); }

Status mesh(const json& m, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(numbers(m, "weights", at));
    return eachObject(m, "primitives", at, primitive, true);
}

Status texture(const json& t, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(t, "sampler", at));
    return index(t, "source", at);
}

Status sampler(const json& s, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(oneOf(s, "magFilter", at, {9728, 9729}));
    OCTEX_RETURN_IF_ERROR(oneOf(s, "minFilter", at, {9728, 9729, 9984, 9985, 9986, 9987}));
    OCTEX_RETURN_IF_ERROR(oneOf(s, "wrapS", at, {33071, 33648, 10497}));
    return oneOf(s, "wrapT", at, {33071, 33648, 10497});
}

Status skin(const json& s, const std::string& at) {
    OCTEX_RETURN_IF_ERROR(index(s, "inverseBindMatrices", at));
    OCTEX_RETURN_IF_ERROR(index(s, "skeleton", at));
    return indices(s, "joints", at, true);
}

Status validateRoot(const json& root, bool allowOutsidePaths) {
    if (!root.is_object()) return invalidData("the JSON is not an object: not glTF");
    const auto buffer = [&](const json& b, const std::string& at) {
        OCTEX_RETURN_IF_ERROR(whole(b, "byteLength", at, 1, kMaxOffset, true, "a byte length (a whole number >= 1)"));
        return uri(b, at, allowOutsidePaths);
    };
    const auto image = [&](const json& i, const std::string& at) {
        OCTEX_RETURN_IF_ERROR(index(i, "bufferView", at));
        OCTEX_RETURN_IF_ERROR(string(i, "mimeType", at));
        return uri(i, at, allowOutsidePaths);
    };
    OCTEX_RETURN_IF_ERROR(object(root, "asset", "", asset, true));
    OCTEX_RETURN_IF_ERROR(extensionsRequired(root));
    OCTEX_RETURN_IF_ERROR(index(root, "scene", ""));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "scenes", "", scene));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "nodes", "", node));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "meshes", "", mesh));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "accessors", "", accessor));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "bufferViews", "", bufferView));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "buffers", "", buffer));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "images", "", image));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "textures", "", texture));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "samplers", "", sampler));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "materials", "", material));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "skins", "", skin));
    OCTEX_RETURN_IF_ERROR(eachObject(root, "animations", "", animation));
    return eachObject(root, "cameras", "", camera);
}

}  // namespace

Status validateGltf(const std::vector<unsigned char>& file, bool allowOutsidePaths) {
    OCTEX_ASSIGN_OR_RETURN(const std::string_view text, jsonText(file));
    OCTEX_RETURN_IF_ERROR(checkNesting(text));
    json root;
    try {
        root = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        // "[json.exception.parse_error.101] parse error at line 1, ...": without the tag.
        std::string what = e.what();
        if (const size_t close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
            what.erase(0, close + 2);
        return invalidData("not JSON: " + what);
    }
    return validateRoot(root, allowOutsidePaths);
}

}  // namespace octex::gltf_detail
