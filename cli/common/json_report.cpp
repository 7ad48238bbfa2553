// Report writers: indented JSON, or `key: value` lines.
#include "octex_cli/json_report.h"

#include <algorithm>
#include <cstdio>

namespace octex::cli {

namespace {

std::string scalarText(const Report& v) {
    if (v.is_string()) return v.get<std::string>();
    return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void flatten(const Report& value, const std::string& key, const std::vector<std::string>& jsonValued,
             std::string& out) {
    const bool asJson = std::find(jsonValued.begin(), jsonValued.end(), key) != jsonValued.end();
    if (value.is_object() && !asJson) {
        for (const auto& [k, v] : value.items()) flatten(v, key.empty() ? k : key + "." + k, jsonValued, out);
        return;
    }
    if (value.is_array() && !asJson && !value.empty() && value.front().is_object()) {
        for (size_t i = 0; i < value.size(); ++i) {
            out += key + "." + std::to_string(i) + ":";
            for (const auto& [k, v] : value[i].items()) out += " " + k + " " + scalarText(v);
            out += "\n";
        }
        return;
    }
    std::string text;
    if (value.is_array() && !asJson) {
        for (const auto& v : value) text += (text.empty() ? "" : " ") + scalarText(v);
    } else {
        text = asJson ? value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) : scalarText(value);
    }
    out += key + ": " + text + "\n";
}

std::FILE* reportStream(const Context& ctx) { return ctx.stdoutCarriesData() ? stderr : stdout; }

}  // namespace

void printJsonReport(const Context& ctx, const Report& report) {
    const std::string text = report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    std::fputs(text.c_str(), reportStream(ctx));
}

void printKeyValueReport(const Context& ctx, const Report& report, const std::vector<std::string>& jsonValued) {
    std::string text;
    flatten(report, "", jsonValued, text);
    std::fputs(text.c_str(), reportStream(ctx));
}

void printReport(const Context& ctx, const Report& report, const std::vector<std::string>& jsonValued) {
    if (ctx.json())
        printJsonReport(ctx, report);
    else
        printKeyValueReport(ctx, report, jsonValued);
}

}  // namespace octex::cli
