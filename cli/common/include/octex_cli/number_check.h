// The check every floating-point option of every tool goes through (DESIGN.md §11):
// CLI11 reads "nan" and "inf" as numbers, which would silently disable a gate.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>

namespace octex::cli {

/// A CLI11 validator for an option holding a double: the text must be a
/// finite number within [min, max], else a usage error (exit 2) naming the
/// value and the range, e.g. `--max-rmse: must be a finite number >= 0, not 'nan'`.
CLI::Validator finiteNumber(double min = -std::numeric_limits<double>::max(),
                            double max = std::numeric_limits<double>::max());

}  // namespace octex::cli
