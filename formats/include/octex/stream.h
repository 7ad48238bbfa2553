// Byte streams for the file formats: sequential, never seeking, so pipes work.
//
// Readers and writers of every octex format take these interfaces. File
// streams wrap a FILE* (a file the caller opened, stdin, stdout; InputFile
// opens one by path); memory streams serve tests and in-process pipelines.
// Every failure is a Status naming the stream.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "octex/status.h"

namespace octex {

/// A sink of bytes.
class OutputStream {
public:
    virtual ~OutputStream() = default;
    /// Writes all n bytes or fails (Io).
    virtual Status write(const void* data, size_t n) = 0;
    /// Pushes buffered bytes to the system (Io on failure, e.g. a full disk).
    virtual Status flush() { return Status::ok(); }
    /// Bytes written so far.
    virtual uint64_t bytesWritten() const = 0;
};

/// A source of bytes.
class InputStream {
public:
    virtual ~InputStream() = default;
    /// Reads up to n bytes; returns how many (0 only at the end of the stream).
    virtual Result<size_t> read(void* data, size_t n) = 0;
    /// Bytes read so far.
    virtual uint64_t bytesRead() const = 0;
    /// What to call the stream in messages: a path, or "<stdin>".
    virtual const std::string& name() const = 0;
};

/// Reads up to n bytes into `data`: fewer only at the end of the stream.
Result<size_t> readUpTo(InputStream& in, void* data, size_t n);

/// Bytes already read from a stream (its magic number, to tell its format),
/// then the rest of the stream: a reader sees the stream from its start.
class PrefixedInputStream final : public InputStream {
public:
    /// `rest` must outlive this stream.
    PrefixedInputStream(std::vector<uint8_t> prefix, InputStream& rest) : m_prefix(std::move(prefix)), m_rest(rest) {}
    Result<size_t> read(void* data, size_t n) override;
    uint64_t bytesRead() const override { return m_read; }
    const std::string& name() const override { return m_rest.name(); }

private:
    std::vector<uint8_t> m_prefix;
    InputStream& m_rest;
    uint64_t m_read = 0;
};

/// Writes to a vector.
class MemoryOutputStream final : public OutputStream {
public:
    Status write(const void* data, size_t n) override;
    uint64_t bytesWritten() const override { return m_bytes.size(); }
    const std::vector<uint8_t>& bytes() const { return m_bytes; }
    std::vector<uint8_t> release() { return std::move(m_bytes); }

private:
    std::vector<uint8_t> m_bytes;
};

/// Keeps nothing, counts the bytes: the size a writer makes.
class CountingOutputStream final : public OutputStream {
public:
    Status write(const void*, size_t n) override {
        m_bytes += n;
        return Status::ok();
    }
    uint64_t bytesWritten() const override { return m_bytes; }

private:
    uint64_t m_bytes = 0;
};

/// Reads from a byte range the caller keeps alive.
class MemoryInputStream final : public InputStream {
public:
    MemoryInputStream(const uint8_t* data, size_t size, std::string name = "<memory>")
        : m_data(data), m_size(size), m_name(std::move(name)) {}
    explicit MemoryInputStream(const std::vector<uint8_t>& bytes, std::string name = "<memory>")
        : MemoryInputStream(bytes.data(), bytes.size(), std::move(name)) {}
    Result<size_t> read(void* data, size_t n) override;
    uint64_t bytesRead() const override { return m_pos; }
    const std::string& name() const override { return m_name; }

private:
    const uint8_t* m_data;
    size_t m_size, m_pos = 0;
    std::string m_name;
};

/// Writes to a FILE* it does not own (stdout, or a file the caller opened).
class FileOutputStream final : public OutputStream {
public:
    FileOutputStream(std::FILE* file, std::string name) : m_file(file), m_name(std::move(name)) {}
    Status write(const void* data, size_t n) override;
    Status flush() override;
    uint64_t bytesWritten() const override { return m_written; }

private:
    std::FILE* m_file;
    std::string m_name;
    uint64_t m_written = 0;
};

/// Reads from a FILE* it does not own (stdin, or a file the caller opened).
class FileInputStream final : public InputStream {
public:
    FileInputStream(std::FILE* file, std::string name) : m_file(file), m_name(std::move(name)) {}
    Result<size_t> read(void* data, size_t n) override;
    uint64_t bytesRead() const override { return m_read; }
    const std::string& name() const override { return m_name; }

private:
    std::FILE* m_file;
    std::string m_name;
    uint64_t m_read = 0;
};

}  // namespace octex
