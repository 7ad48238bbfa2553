// The bleed tolerance of validity for minification (lib/include/octex/mip.h,
// minifiableNodes; DESIGN.md §4): the `--bleed-tolerance T` option of oct-mip
// and oct-pack, and the metadata member "bleed_tolerance" that records it in a
// texture (formats/oct/SPEC.md §4.4; read by bleedToleranceOf, texture_file.h).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "octex/status.h"
#include "octex_cli/json_report.h"

namespace octex::cli {

/// Declares `--bleed-tolerance T` into `tolerance`: a finite number >= 0, or
/// `inf` (validity off: every node with a mip value is valid), per channel in
/// the stored encoding scaled to [0,1] (DESIGN.md §12.1). Any other text is a
/// usage error (exit 2) naming the value.
CLI::Option* addBleedToleranceOption(CLI::App& app, double& tolerance, const std::string& help);

/// `metadata` (a JSON object, as stored) with "bleed_tolerance" set to
/// `tolerance`: the number, or "inf" (JSON has no infinity). InvalidData
/// naming `name` when it is not a JSON object.
Result<std::string> withBleedTolerance(const std::string& metadata, double tolerance, const std::string& name);

/// A tolerance in a report or in metadata: the number, or "inf".
Report bleedToleranceValue(double tolerance);

}  // namespace octex::cli
