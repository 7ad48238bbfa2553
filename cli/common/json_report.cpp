// The --json report writer.
#include "octex_cli/json_report.h"

#include <cstdio>

namespace octex::cli {

void printJsonReport(const Context& ctx, const nlohmann::json& report) {
    const std::string text =
        report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    std::fputs(text.c_str(), ctx.stdoutCarriesData() ? stderr : stdout);
}

}  // namespace octex::cli
