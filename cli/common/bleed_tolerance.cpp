// --bleed-tolerance and the "bleed_tolerance" metadata member.
#include "octex_cli/bleed_tolerance.h"

#include <cmath>
#include <cstdlib>

#include "octex/mip.h"

namespace octex::cli {
namespace {

constexpr const char* kMember = "bleed_tolerance";

Result<Report> parseObject(const std::string& metadata, const std::string& name) {
    Report object = Report::parse(metadata.empty() ? "{}" : metadata, nullptr, false);
    if (!object.is_object()) return invalidData(name + ": metadata is not a JSON object");
    return object;
}

}  // namespace

CLI::Option* addBleedToleranceOption(CLI::App& app, double& tolerance, const std::string& help) {
    CLI::Validator check(
        [](std::string& text) {
            if (text == "inf") return std::string();
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            const bool ok = !text.empty() && *end == '\0' && std::isfinite(v) && v >= 0.0;
            return ok ? std::string() : "must be a finite number >= 0 or 'inf', not '" + text + "'";
        },
        "NUMBER >= 0 or inf");
    return app.add_option("--bleed-tolerance", tolerance, help)->check(check);
}

Result<std::string> withBleedTolerance(const std::string& metadata, double tolerance, const std::string& name) {
    OCTEX_ASSIGN_OR_RETURN(Report object, parseObject(metadata, name));
    object[kMember] = bleedToleranceValue(tolerance);
    return object.dump();
}

Report bleedToleranceValue(double tolerance) { return std::isinf(tolerance) ? Report("inf") : Report(tolerance); }

}  // namespace octex::cli
