// Status and Result: how every octex library call reports failure.
//
// The library never prints, exits, aborts or throws on bad data: each fallible
// call returns a Status (or a Result<T> holding either a value or a Status).
// The command-line tools map the error kind to their exit code (DESIGN.md §11).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace octex {

/// What kind of failure a Status reports.
enum class Errc {
    Ok = 0,
    InvalidArgument,  ///< the caller passed an impossible value (a depth over the maximum, ...)
    InvalidData,      ///< the input is malformed, corrupt, truncated or inconsistent
    Unsupported,      ///< well-formed but not readable by this version (a newer format)
    LimitExceeded,    ///< the input needs more than a limit the caller set (memory, size)
    Io,               ///< the system failed: a file cannot be opened, a read or write failed
    Internal,         ///< a bug or a third-party failure
    /// The command line asks for something impossible. Raised only by the
    /// command-line tools' own checks of their options (octex::cli::usageError),
    /// never by the library: an InvalidArgument from the library reaching a tool
    /// is the tool's bug, not the user's mistake, and exits as such.
    Usage,
};

/// A success or an error with a one-line message naming the thing at fault.
class [[nodiscard]] Status {
public:
    /// Success.
    Status() = default;
    Status(Errc code, std::string message) : m_code(code), m_message(std::move(message)) {}

    static Status ok() { return {}; }

    bool isOk() const { return m_code == Errc::Ok; }
    explicit operator bool() const { return isOk(); }
    Errc code() const { return m_code; }
    /// One line, no trailing newline, no tool or file prefix (the caller adds those).
    const std::string& message() const { return m_message; }

    /// The same error with `context + ": "` put in front of the message, unless
    /// the message starts with it already (an error from a stream that names
    /// its file, passed up through a caller that names the same file).
    Status withContext(const std::string& context) const {
        if (isOk() || m_message.compare(0, context.size() + 2, context + ": ") == 0) return *this;
        return {m_code, context + ": " + m_message};
    }

private:
    Errc m_code = Errc::Ok;
    std::string m_message;
};

inline Status invalidData(std::string message) { return {Errc::InvalidData, std::move(message)}; }
inline Status invalidArgument(std::string message) { return {Errc::InvalidArgument, std::move(message)}; }
inline Status ioError(std::string message) { return {Errc::Io, std::move(message)}; }
inline Status unsupported(std::string message) { return {Errc::Unsupported, std::move(message)}; }
inline Status limitExceeded(std::string message) { return {Errc::LimitExceeded, std::move(message)}; }
inline Status internalError(std::string message) { return {Errc::Internal, std::move(message)}; }

/// Either a value or an error Status.
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : m_value(std::move(value)) {}       // NOLINT: implicit by design
    Result(Status error) : m_value(std::move(error)) {}  // NOLINT: implicit by design

    bool isOk() const { return std::holds_alternative<T>(m_value); }
    explicit operator bool() const { return isOk(); }

    /// The error; Status::ok() when this holds a value.
    Status status() const { return isOk() ? Status::ok() : std::get<Status>(m_value); }

    /// The value. Precondition: isOk().
    T& value() & { return std::get<T>(m_value); }
    const T& value() const& { return std::get<T>(m_value); }
    T&& value() && { return std::get<T>(std::move(m_value)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

private:
    std::variant<T, Status> m_value;
};

}  // namespace octex

/// Returns the Status of `expr` from the enclosing function when it is an error.
#define OCTEX_RETURN_IF_ERROR(expr)                      \
    do {                                                 \
        ::octex::Status octex_status_ = (expr);          \
        if (!octex_status_.isOk()) return octex_status_; \
    } while (0)

#define OCTEX_CONCAT_INNER_(a, b) a##b
#define OCTEX_CONCAT_(a, b) OCTEX_CONCAT_INNER_(a, b)
/// `OCTEX_ASSIGN_OR_RETURN(auto x, f())`: declares x from a Result, or returns its error.
#define OCTEX_ASSIGN_OR_RETURN(lhs, expr) \
    OCTEX_ASSIGN_OR_RETURN_IMPL_(OCTEX_CONCAT_(octex_result_, __LINE__), lhs, expr)
#define OCTEX_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
    auto tmp = (expr);                               \
    if (!tmp.isOk()) return tmp.status();            \
    lhs = std::move(tmp).value()
