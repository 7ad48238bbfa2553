// oct-sample's points: text lines or float64 triples (point_reader.h).
#include "octex_cli/point_reader.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <string>
#include <string_view>

namespace octex::cli {

namespace {

constexpr size_t kMaxLineBytes = 4096;    // a longer text line is an error
constexpr size_t kBinaryPointBytes = 24;  // float64 x, y, z

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// A line as quoted in an error message: at most 40 bytes, non-printable bytes as '?'.
std::string quoted(std::string_view line) {
    std::string q;
    for (const char c : line.substr(0, 40)) q += (c >= 0x20 && c < 0x7f) ? c : '?';
    if (line.size() > 40) q += "...";
    return "'" + q + "'";
}

/// Parses one text line into xyz. Returns how many numbers it holds: 0 for a blank
/// or comment line, 3 for a point, -1 for anything else.
int parseLine(std::string_view line, double* xyz) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const char* p = line.data();
    const char* const end = p + line.size();
    int n = 0;
    for (;;) {
        while (p < end && isSpace(*p)) ++p;
        if (p == end) return n;
        if (n == 3) return -1;
        if (*p == '+' && p + 1 < end && p[1] != '-' && p[1] != '+') ++p;
        const auto [next, ec] = std::from_chars(p, end, xyz[n], std::chars_format::general);
        if (ec != std::errc() || (next < end && !isSpace(*next))) return -1;
        p = next;
        ++n;
    }
}

double getF64(const unsigned char* b) {
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u |= uint64_t(b[i]) << (8 * i);
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
}

}  // namespace

PointReader::PointReader(InputStream& in, bool binary, size_t readBytes)
    : m_in(in), m_binary(binary), m_readBytes(readBytes), m_buf(readBytes) {}

Status PointReader::next(std::vector<double>& xyz, size_t max) {
    xyz.clear();
    return m_binary ? nextBinary(xyz, max) : nextText(xyz, max);
}

/// Moves the unread bytes to the front and reads more after them; false at the end.
Result<bool> PointReader::refill() {
    if (m_eof) return false;
    std::memmove(m_buf.data(), m_buf.data() + m_begin, m_end - m_begin);
    m_end -= m_begin;
    m_begin = 0;
    if (m_buf.size() - m_end < m_readBytes) m_buf.resize(m_end + m_readBytes);
    OCTEX_ASSIGN_OR_RETURN(const size_t got, m_in.read(m_buf.data() + m_end, m_readBytes));
    m_end += got;
    m_eof = got == 0;
    return got > 0;
}

Status PointReader::nextText(std::vector<double>& xyz, size_t max) {
    while (xyz.size() < 3 * max) {
        const char* nl = static_cast<const char*>(std::memchr(m_buf.data() + m_begin, '\n', m_end - m_begin));
        if (!nl) {
            if (m_end - m_begin > kMaxLineBytes) return lineError(m_line + 1, "longer than 4096 bytes");
            OCTEX_ASSIGN_OR_RETURN(const bool more, refill());
            if (more) continue;
            if (m_begin == m_end) break;
            nl = m_buf.data() + m_end;  // a last line without a newline
        }
        const char* const begin = m_buf.data() + m_begin;
        const std::string_view line(begin, size_t(nl - begin));
        ++m_line;
        if (line.size() > kMaxLineBytes) return lineError(m_line, "longer than 4096 bytes");
        m_begin = std::min(m_end, size_t(nl - m_buf.data()) + 1);
        double p[3];
        const int n = parseLine(line, p);
        if (n == 0) continue;
        if (n != 3) return lineError(m_line, "expected three numbers 'x y z', got " + quoted(line));
        xyz.insert(xyz.end(), p, p + 3);
    }
    return Status::ok();
}

Status PointReader::nextBinary(std::vector<double>& xyz, size_t max) {
    // Reads a point past the chunk, so a partial point at the end of the input
    // is found before the last whole points go out.
    while (m_end - m_begin < kBinaryPointBytes * (max + 1)) {
        OCTEX_ASSIGN_OR_RETURN(const bool more, refill());
        if (!more) break;
    }
    const size_t avail = m_end - m_begin, points = std::min(max, avail / kBinaryPointBytes);
    if (m_eof && avail < kBinaryPointBytes * (max + 1) && avail % kBinaryPointBytes != 0)
        return invalidData(m_in.name() + ": truncated: " + std::to_string(avail % kBinaryPointBytes) +
                           " bytes after the last point (a binary point is 24 bytes: float64 x y z)");
    const auto* b = reinterpret_cast<const unsigned char*>(m_buf.data() + m_begin);
    xyz.resize(3 * points);
    for (size_t i = 0; i < 3 * points; ++i) xyz[i] = getF64(b + 8 * i);
    m_begin += kBinaryPointBytes * points;
    return Status::ok();
}

Status PointReader::lineError(uint64_t line, const std::string& what) const {
    return invalidData(m_in.name() + ": line " + std::to_string(line) + ": " + what);
}

}  // namespace octex::cli
