// A file opened by path for reading, as a stream: every input octex opens by
// name (a tool's inputs, a texture, a camera file) is opened this way, so a
// directory is refused alike everywhere.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "octex/status.h"
#include "octex/stream.h"

namespace octex {

/// An input file it owns and closes. A regular file is also readable at any
/// offset (readAt, for .octr tiles); a pipe or a device only as a stream.
/// Not thread-safe, but readAt() may be called from any number of threads
/// once no one reads the stream.
class InputFile final : public InputStream {
public:
    /// Opens `path`, named by it in messages. Io "PATH: REASON" when it cannot
    /// be opened or examined, Io "PATH: is a directory" for a directory. A
    /// pipe or device opens as it is (a FIFO waits for its writer).
    static Result<std::unique_ptr<InputFile>> open(const std::string& path);

    ~InputFile() override;
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    /// Io "PATH: read failed: REASON" on a failed read.
    Result<size_t> read(void* data, size_t n) override;
    uint64_t bytesRead() const override { return m_stream.bytesRead(); }
    const std::string& name() const override { return m_stream.name(); }

    /// Whether it is a regular file: its size is known and readAt() works.
    bool isRegular() const { return m_regular; }
    /// Its size in bytes when it was opened (0 unless a regular file).
    uint64_t size() const { return m_size; }
    /// Reads up to n bytes at `offset` without moving the stream (pread):
    /// fewer only where the file now ends. Io naming the reason on failure
    /// (the caller names the file and the part). Regular files only.
    Result<size_t> readAt(uint64_t offset, void* data, size_t n) const;

private:
    InputFile(std::FILE* file, const std::string& path, bool regular, uint64_t size);

    std::FILE* m_file;
    FileInputStream m_stream;
    const bool m_regular;
    const uint64_t m_size;
};

}  // namespace octex
