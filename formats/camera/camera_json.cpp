// The camera JSON file: a closed set of keys, strictly typed, canonical on output.
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "octex/camera_file.h"
#include "octex/input_file.h"
#include "octex/output_file.h"

namespace octex {

namespace {

using nlohmann::json;

// Camera JSON is one object of numbers and arrays of numbers: nothing nests deeper
// than an array inside the top-level object (depth 1), so deeper values are
// skipped while parsing (the parser is iterative) and the file refused.
constexpr int kMaxDepth = 1;
// A parse error message longer than this (a huge number literal) is cut.
constexpr size_t kMaxDetail = 160;

const char* const kKeys[] = {"height", "ortho_height", "position", "target", "up", "width", "yfov_deg"};

Status bad(const std::string& name, const std::string& what) { return invalidData(name + ": " + what); }

// nlohmann's exception text without its "[json.exception.parse_error.101] " prefix.
std::string detail(const json::exception& e) {
    std::string text = e.what();
    const size_t close = text.find("] ");
    if (text.rfind("[json.exception.", 0) == 0 && close != std::string::npos) text.erase(0, close + 2);
    if (text.size() > kMaxDetail) text = text.substr(0, kMaxDetail) + "...";
    return text;
}

Result<std::array<double, 3>> vec3(const json& j, const char* key, const std::string& name) {
    if (!j.is_array() || j.size() != 3) return bad(name, std::string("\"") + key + "\" must be an array of 3 numbers");
    std::array<double, 3> v{};
    for (size_t i = 0; i < 3; ++i) {
        if (!j[i].is_number()) return bad(name, std::string("\"") + key + "\" must be an array of 3 numbers");
        v[i] = j[i].get<double>();
    }
    return v;
}

Result<double> number(const json& j, const char* key, const std::string& name) {
    if (!j.is_number()) return bad(name, std::string("\"") + key + "\" must be a number");
    return j.get<double>();
}

Result<int> pixels(const json& j, const char* key, const std::string& name) {
    const std::string what =
        std::string("\"") + key + "\" must be an integer from 1 to " + std::to_string(kMaxCameraPixels);
    if (!j.is_number()) return bad(name, what);
    const double v = j.get<double>();
    if (!(v >= 1 && v <= kMaxCameraPixels) || v != std::floor(v)) return bad(name, what);
    return static_cast<int>(v);
}

// Shortest decimal form that reads back to the same double (nlohmann's Grisu2 dump).
std::string num(double v) { return json(v).dump(); }

std::string vecJson(const std::array<double, 3>& v) {
    return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]";
}

}  // namespace

Result<Camera> parseCamera(const std::string& text, const std::string& name) {
    bool tooDeep = false;
    std::set<std::string> seen;
    std::string repeated;
    const json::parser_callback_t callback = [&](int depth, json::parse_event_t event, json& parsed) {
        if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
            depth > kMaxDepth) {
            tooDeep = true;
            return false;
        }
        if (event == json::parse_event_t::key && depth == 1 && !seen.insert(parsed.get<std::string>()).second &&
            repeated.empty())
            repeated = parsed.get<std::string>();
        return true;
    };
    json j;
    try {
        j = json::parse(text, callback);
    } catch (const json::exception& e) {
        return bad(name, "not valid JSON: " + detail(e));
    }
    if (!j.is_object()) return bad(name, "not a JSON object");
    if (tooDeep) return bad(name, "nests deeper than a camera file does (arrays of numbers only)");
    if (!repeated.empty()) return bad(name, "key \"" + repeated + "\" appears more than once");
    for (const auto& item : j.items()) {
        bool known = false;
        for (const char* k : kKeys) known = known || item.key() == k;
        if (!known)
            return bad(name, "unknown key \"" + item.key() +
                                 "\" (a camera has position, target, up, yfov_deg, width, height, ortho_height)");
    }
    for (const char* k : kKeys) {
        if (std::strcmp(k, "ortho_height") != 0 && !j.contains(k))
            return bad(name, std::string("missing key \"") + k + "\"");
    }

    Camera c;
    OCTEX_ASSIGN_OR_RETURN(c.position, vec3(j["position"], "position", name));
    OCTEX_ASSIGN_OR_RETURN(c.target, vec3(j["target"], "target", name));
    OCTEX_ASSIGN_OR_RETURN(c.up, vec3(j["up"], "up", name));
    OCTEX_ASSIGN_OR_RETURN(c.yfovDeg, number(j["yfov_deg"], "yfov_deg", name));
    OCTEX_ASSIGN_OR_RETURN(c.width, pixels(j["width"], "width", name));
    OCTEX_ASSIGN_OR_RETURN(c.height, pixels(j["height"], "height", name));
    if (j.contains("ortho_height")) {
        OCTEX_ASSIGN_OR_RETURN(const double h, number(j["ortho_height"], "ortho_height", name));
        c.orthoHeight = h;
    }
    const Status valid = c.validate();
    if (!valid) return bad(name, valid.message());
    return c;
}

Result<Camera> readCamera(const std::string& path) {
    OCTEX_ASSIGN_OR_RETURN(const std::unique_ptr<InputFile> in, InputFile::open(path));
    std::string text;
    std::vector<char> chunk(1 << 16);
    for (;;) {
        OCTEX_ASSIGN_OR_RETURN(const size_t n, in->read(chunk.data(), chunk.size()));
        if (n == 0) break;
        text.append(chunk.data(), n);
        if (text.size() > kMaxCameraFileBytes)
            return invalidData(path + ": larger than " + std::to_string(kMaxCameraFileBytes) +
                               " bytes: not a camera file");
    }
    return parseCamera(text, path);
}

std::string cameraJson(const Camera& c) {
    std::string s = "{\n";
    s += "  \"height\": " + std::to_string(c.height) + ",\n";
    if (c.orthoHeight) s += "  \"ortho_height\": " + num(*c.orthoHeight) + ",\n";
    s += "  \"position\": " + vecJson(c.position) + ",\n";
    s += "  \"target\": " + vecJson(c.target) + ",\n";
    s += "  \"up\": " + vecJson(c.up) + ",\n";
    s += "  \"width\": " + std::to_string(c.width) + ",\n";
    s += "  \"yfov_deg\": " + num(c.yfovDeg) + "\n";
    s += "}\n";
    return s;
}

Status writeCamera(const Camera& camera, const std::string& path) {
    const Status valid = camera.validate();
    if (!valid) return valid.withContext(path);
    const std::string text = cameraJson(camera);
    return writeFileAtomically(path, text.data(), text.size());
}

}  // namespace octex
