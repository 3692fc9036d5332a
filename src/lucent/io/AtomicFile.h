#pragma once
// Writes a file so that readers never see half of it: bytes go to a temporary file in
// the target's directory (same file system, so the rename is atomic), which is renamed
// over the target by Commit(). Destroying an uncommitted AtomicFile removes the
// temporary and leaves the target as it was. No fsync: a crash may lose the new file,
// but never leaves a truncated one under the target's name.
//
// Not thread safe; one writer per object. Writes are buffered (1 MiB).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "lucent/core/Result.h"

namespace lucent::io {

class AtomicFile {
public:
    static Result<AtomicFile> Create(const std::filesystem::path& target);

    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&& other) noexcept;
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    ~AtomicFile();

    Result<void> Write(std::span<const std::byte> bytes);
    Result<void> Write(std::string_view text) { return Write(std::as_bytes(std::span(text.data(), text.size()))); }

    // Overwrites bytes already written (a header field known only at the end: LAZ's
    // chunk table position). Flushes first; the next Write still appends.
    Result<void> WriteAt(std::uint64_t offset, std::span<const std::byte> bytes);

    // Flushes, closes and renames the temporary over the target. After a failure the
    // temporary is gone and the target untouched.
    Result<void> Commit();

    // Writes out what is buffered (another process may then write the temporary too).
    Result<void> Flush();

    const std::filesystem::path& Target() const { return target_; }
    const std::filesystem::path& TemporaryPath() const { return temporary_; }

private:
    AtomicFile(std::filesystem::path target, std::filesystem::path temporary, int fd);
    Result<void> WriteAll(std::span<const std::byte> bytes);
    void Abandon();  // closes and removes the temporary

    std::filesystem::path target_, temporary_;
    int fd_ = -1;
    std::vector<std::byte> buffer_;
};

}  // namespace lucent::io
