// The shell of every octex tool (DESIGN.md §11): flag parsing with CLI11, the
// common flags, and the mapping of everything that can go wrong to one
// message on stderr and one of the exit codes of exit_codes.h.
//
//     int main(int argc, char** argv) {
//         octex::cli::Command cmd("oct-blur", "Blur the leaves of a texture");  // a sketch
//         cmd.setFormats({octex::TextureFormat::Oct});
//         std::string input, output;
//         octex::cli::TextureInputOptions in;    // texture_input.h
//         octex::cli::TextureOutputOptions out;  // texture_output.h
//         cmd.app().add_option("INPUT", input, "texture to read ('-' = stdin)")->required();
//         cmd.app().add_option("-o,--output", output, "texture to write ('-' = stdout)")
//             ->required();
//         in.addMaxMemoryOption(cmd.app());
//         out.addCompressOption(cmd.app());
//         cmd.addThreads();
//         return cmd.run(argc, argv, [&](octex::cli::Context& ctx) -> octex::Status {
//             OCTEX_ASSIGN_OR_RETURN(auto source, ctx.openInput(input));
//             OCTEX_ASSIGN_OR_RETURN(auto sink, ctx.openOutput(output, true));
//             OCTEX_ASSIGN_OR_RETURN(octex::OctFile file, octex::cli::readOctTexture(*source, in));
//             ...  // work on file.tree
//             octex::cli::Report metadata = octex::cli::Report::parse(file.metadata);
//             OCTEX_RETURN_IF_ERROR(octex::cli::appendHistory(ctx, metadata, {{"filter", "box"}}));  // history.h
//             return octex::cli::writeOctTexture(*sink, file.tree, metadata.dump(), out).status();
//         });
//     }
//
// cli/oct-mip/main.cpp is a real one of this shape; it appends no history
// entry, because it only adds values derived from the texture (DESIGN.md §4).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>

#include "octex/status.h"
#include "octex/versions.h"
#include "octex_cli/context.h"
#include "octex_cli/exit_codes.h"

namespace octex::cli {

/// One tool's command line. Declares -h/--help, --version, -q/--quiet and
/// -v/--verbose; --threads and --json on request. The --help epilogue lists
/// the exit codes.
class Command {
public:
    /// `toolName` is used in every message and in --version; `description`
    /// is one line, the first of --help.
    Command(std::string toolName, std::string description);
    Command(const Command&) = delete;
    Command& operator=(const Command&) = delete;

    /// The parser, to declare the tool's own options and positionals.
    CLI::App& app() { return m_app; }

    /// Adds `-j,--threads N`: worker threads, 0 (the default) = all cores.
    void addThreads();
    /// Adds `--json`: a machine-readable report (see json_report.h).
    void addJson();
    /// What --version lists after `formats:`, e.g. "oct 1.0 octr 2.1".
    void setFormatVersions(std::string versions);
    /// setFormatVersions with the versions this library reads and writes of
    /// `formats`: {Oct, Octr} lists "oct 1.0 octr 2.1".
    void setFormats(std::initializer_list<TextureFormat> formats);

    /// Runs the tool and returns its exit code, for main() to return:
    ///  1. Sets the C locale (numbers print and parse with '.' whatever the
    ///     environment says), and has every catchable signal that would end
    ///     the process (SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ, ...; not one
    ///     the parent ignores) remove the run's temporary outputs
    ///     (removeTemporaryOutputs) before the process dies by it.
    ///  2. Parses. --help: the help on stdout, kExitOk. --version:
    ///     `TOOL VERSION (liboctex VERSION) formats: ...` on stdout, kExitOk.
    ///     Any parse error: one line, `TOOL: error: MESSAGE (see 'TOOL --help')`
    ///     on stderr, kExitUsage. CLI11's own codes never escape.
    ///  3. Calls `body`. An error Status: `TOOL: error: MESSAGE` on stderr and
    ///     exitCodeFor(status). std::bad_alloc: "out of memory", kExitSystem.
    ///     Any other exception: "internal error: WHAT", kExitInvalid. Ok with
    ///     Context::failGate() called: kExitGate.
    ///  4. Flushes stdout: when that or an earlier stdout write failed and the
    ///     run had otherwise succeeded (ok or gate), an error and kExitSystem.
    /// Call it once.
    int run(int argc, char** argv, std::function<Status(Context&)> body);

private:
    std::optional<int> parse(int argc, char** argv);
    int runBody(Context& ctx, const std::function<Status(Context&)>& body) const;
    int finishStdout(int code) const;
    std::string versionLine() const;
    Verbosity verbosity() const;

    const std::string m_name;
    std::string m_formats;
    CLI::App m_app;
    bool m_quiet = false;
    bool m_verbose = false;
    bool m_json = false;
    unsigned m_threads = 0;
};

}  // namespace octex::cli
