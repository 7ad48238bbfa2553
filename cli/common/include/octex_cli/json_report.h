// Reports (DESIGN.md §11): machine-readable JSON with --json, or stable
// `key: value` text, on stdout unless stdout carries data.
#pragma once

#include <nlohmann/json.hpp>

#include "octex_cli/context.h"

namespace octex::cli {

/// A report: members keep the order they were added in, in both forms.
using Report = nlohmann::ordered_json;

/// Prints `report` as indented JSON and a newline: on stdout, or on stderr
/// when `ctx.stdoutCarriesData()` (call it after opening the outputs).
/// Printed whatever the verbosity: the user asked for it. Invalid UTF-8 in
/// strings is replaced, never thrown. A failed stdout write is caught by
/// Command::run()'s final check.
void printJsonReport(const Context& ctx, const Report& report);

/// Prints `report` as one `key: value` line per scalar, to the same stream as
/// printJsonReport. Nested objects give dotted keys (`layout.channels: 3`);
/// an array of scalars is one line of space-separated values; an array of
/// objects gives one line per element, `key.INDEX: k1 v1 k2 v2`; a member
/// named in `jsonValued` is printed as one line of compact JSON.
void printKeyValueReport(const Context& ctx, const Report& report, const std::vector<std::string>& jsonValued = {});

/// printJsonReport with --json, printKeyValueReport otherwise.
void printReport(const Context& ctx, const Report& report, const std::vector<std::string>& jsonValued = {});

}  // namespace octex::cli
