// finiteNumber: strtod over the whole text, then finiteness, then the range.
#include "octex_cli/number_check.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace octex::cli {
namespace {

std::string number(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

}  // namespace

CLI::Validator finiteNumber(double min, double max) {
    const bool lower = min > -std::numeric_limits<double>::max();
    const bool upper = max < std::numeric_limits<double>::max();
    std::string range = "a finite number";
    if (lower && upper)
        range += " in [" + number(min) + ", " + number(max) + "]";
    else if (lower)
        range += " >= " + number(min);
    else if (upper)
        range += " <= " + number(max);
    return CLI::Validator(
        [min, max, range](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            const bool ok = !text.empty() && *end == '\0' && std::isfinite(v) && v >= min && v <= max;
            return ok ? std::string() : "must be " + range + ", not '" + text + "'";
        },
        range == "a finite number" ? "NUMBER" : "NUMBER, " + range.substr(16));
}

}  // namespace octex::cli
