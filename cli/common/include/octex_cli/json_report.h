// The --json report (DESIGN.md §11): machine-readable, on stdout unless
// stdout carries data.
#pragma once

#include <nlohmann/json.hpp>

#include "octex_cli/context.h"

namespace octex::cli {

/// Prints `report` as indented JSON and a newline: on stdout, or on stderr
/// when `ctx.stdoutCarriesData()` (call it after opening the outputs).
/// Printed whatever the verbosity: the user asked for it. Invalid UTF-8 in
/// strings is replaced, never thrown. A failed stdout write is caught by
/// Command::run()'s final check.
void printJsonReport(const Context& ctx, const nlohmann::json& report);

}  // namespace octex::cli
