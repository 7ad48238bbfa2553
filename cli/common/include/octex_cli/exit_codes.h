// The exit codes every octex tool returns (DESIGN.md §11), and the mapping
// from a library Status to them.
#pragma once

#include <string>
#include <utility>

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

/// A usage error: the command line asks for something impossible (a value out
/// of range, a conflicting combination, stdin named twice). Only a tool's own
/// checks of its options return it; exit kExitUsage.
inline Status usageError(std::string message) { return {Errc::Usage, std::move(message)}; }

/// The exit code for `status`: kExitOk when it is ok, kExitSystem for Io,
/// kExitUsage for Usage (usageError), kExitInvalid for every other error,
/// InvalidArgument included: the library reports a value it cannot take as
/// InvalidArgument, and a tool that passed one on without checking it has a
/// bug, which must not look like the user's mistake.
int exitCodeFor(const Status& status);

}  // namespace octex::cli
