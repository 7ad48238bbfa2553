// The exit codes every octex tool returns (DESIGN.md §11), and the mapping
// from a library Status to them.
#pragma once

#include "octex/status.h"

namespace octex::cli {

/// Success.
inline constexpr int kExitOk = 0;
/// The input is invalid or incomplete, or the work failed: retrying will not help.
inline constexpr int kExitInvalid = 1;
/// Usage: an unknown flag, a bad flag value, a conflicting combination.
inline constexpr int kExitUsage = 2;
/// The system failed: a file named on the command line cannot be opened, a
/// write fails, the disk is full. A farm job may retry.
inline constexpr int kExitSystem = 3;
/// A gate failed (`--max-ratio`, `--max-rmse`): the work was done and is over budget.
inline constexpr int kExitGate = 4;

/// The exit code for `status`: kExitOk when it is ok, kExitSystem for Io,
/// kExitUsage for InvalidArgument, kExitInvalid for every other error.
int exitCodeFor(const Status& status);

}  // namespace octex::cli
