// Command::run(): parse, run the body, map every outcome to one exit code.
#include "octex_cli/command.h"

#include <cerrno>
#include <clocale>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <locale>
#include <new>
#include <optional>

#include <tbb/global_control.h>

#include "octex/file_mode.h"
#include "octex/output_file.h"

namespace octex::cli {
namespace {

constexpr const char* kExitCodesEpilogue =
    "Exit status: 0 success, 1 invalid input or failed work, 2 usage error,\n"
    "3 system failure (cannot open or write a file), 4 a gate failed.";

// CLI11's messages may span lines; ours are one line each.
std::string oneLine(std::string text) {
    for (char& c : text)
        if (c == '\n') c = ' ';
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text;
}

// The signals whose default action ends the process and that a program can
// catch: a tool they stop removes its temporary outputs first, then dies by the
// same signal, so its parent sees what happened.
constexpr int kFatalSignals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGPIPE,   SIGALRM,
                                 SIGUSR1, SIGUSR2, SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF};

extern "C" void removeTemporariesAndDie(int sig) {
    removeTemporaryOutputs();
    // SA_RESETHAND restored the default action and SA_NODEFER left the signal
    // unblocked: raising it again ends the process by it.
    ::raise(sig);
}

/// Installs removeTemporariesAndDie for every fatal signal not ignored (a
/// signal ignored by the parent, as nohup does SIGHUP, stays ignored).
void removeTemporariesOnFatalSignals() {
    for (int sig : kFatalSignals) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = removeTemporariesAndDie;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESETHAND | SA_NODEFER;
        ::sigaction(sig, &action, nullptr);
    }
}

}  // namespace

Command::Command(std::string toolName, std::string description)
    : m_name(std::move(toolName)), m_app(std::move(description), m_name) {
    m_app.footer(kExitCodesEpilogue);
    m_app.set_version_flag(
        "--version", [this] { return versionLine(); }, "Print the tool, library and format versions and exit");
    CLI::Option* quiet = m_app.add_flag("-q,--quiet", m_quiet, "Print errors only, no progress");
    m_app.add_flag("-v,--verbose", m_verbose, "Also print stage summaries and statistics")->excludes(quiet);
}

void Command::addThreads() {
    m_app.add_option("-j,--threads", m_threads, "Worker threads, 0 = all cores")->capture_default_str();
}

void Command::addJson() {
    m_app.add_flag("--json", m_json, "Print a JSON report (on stdout, or stderr when stdout carries data)");
}

void Command::setFormatVersions(std::string versions) { m_formats = std::move(versions); }

void Command::setFormats(std::initializer_list<TextureFormat> formats) {
    std::string versions;
    for (const TextureFormat f : formats)
        versions += (versions.empty() ? "" : " ") + std::string(toString(f)) + " " + formatVersion(f);
    setFormatVersions(versions);
}

int Command::run(int argc, char** argv, std::function<Status(Context&)> body) {
    std::locale::global(std::locale::classic());
    std::setlocale(LC_ALL, "C");
    removeTemporariesOnFatalSignals();
    newFileMode();  // reads the umask (by setting it) before any thread can create a file
    if (std::optional<int> code = parse(argc, argv)) return finishStdout(*code);
    Context ctx(m_name, verbosity(), m_threads, m_json);
    return finishStdout(runBody(ctx, body));
}

std::optional<int> Command::parse(int argc, char** argv) {
    try {
        m_app.parse(argc, argv);
        return std::nullopt;
    } catch (const CLI::CallForHelp&) {
        std::fputs(m_app.help().c_str(), stdout);
    } catch (const CLI::CallForVersion& e) {
        std::printf("%s\n", e.what());
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "%s: error: %s (see '%s --help')\n", m_name.c_str(), oneLine(e.what()).c_str(),
                     m_name.c_str());
        return kExitUsage;
    }
    return kExitOk;
}

int Command::runBody(Context& ctx, const std::function<Status(Context&)>& body) const {
    // --threads N caps every oneTBB algorithm the library runs; outputs do not depend on it.
    std::optional<tbb::global_control> threadLimit;
    if (ctx.threads() > 0) threadLimit.emplace(tbb::global_control::max_allowed_parallelism, size_t(ctx.threads()));
    try {
        const Status status = body(ctx);
        if (!status.isOk()) {
            ctx.error(status.message());
            return exitCodeFor(status);
        }
        return ctx.gateFailed() ? kExitGate : kExitOk;
    } catch (const std::bad_alloc&) {
        ctx.error("out of memory");
        return kExitSystem;
    } catch (const std::exception& e) {
        ctx.error(std::string("internal error: ") + e.what());
    } catch (...) {
        ctx.error("internal error: unknown exception");
    }
    return kExitInvalid;
}

// A write to stdout can fail late (a full disk behind `> file`, a closed
// pipe with SIGPIPE ignored): without this check the tool would exit 0.
int Command::finishStdout(int code) const {
    errno = 0;
    const bool flushed = std::fflush(stdout) == 0;
    const int err = errno;
    std::cout.flush();  // synced with stdio: its state records a failed << on it
    if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
    if (code != kExitOk && code != kExitGate) return code;  // already reported
    std::fprintf(stderr, "%s: error: <stdout>: write failed%s%s\n", m_name.c_str(), err ? ": " : "",
                 err ? std::strerror(err) : "");
    return kExitSystem;
}

std::string Command::versionLine() const {
    std::string line = m_name + " " + octexVersion() + " (liboctex " + octexVersion() + ")";
    if (!m_formats.empty()) line += " formats: " + m_formats;
    return line;
}

Verbosity Command::verbosity() const {
    if (m_quiet) return Verbosity::Quiet;
    return m_verbose ? Verbosity::Verbose : Verbosity::Normal;
}

}  // namespace octex::cli
