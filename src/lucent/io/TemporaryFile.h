#pragma once
// A scratch file for a job's spill (out-of-core render): created with no name in a
// folder (O_TMPFILE, else a unique name removed at once), so the disk space goes back
// to the system on any exit of the process, a crash or a kill included, and no file is
// ever left behind. Read and written at offsets; not copyable.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Result.h"

namespace lucent::io {

class TemporaryFile {
public:
    // In `folder` (which must exist); errors name it.
    static Result<TemporaryFile> Create(const std::filesystem::path& folder);
    TemporaryFile() = default;  // none yet
    ~TemporaryFile();
    TemporaryFile(TemporaryFile&& other) noexcept;
    TemporaryFile& operator=(TemporaryFile&& other) noexcept;
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;

    // All of `bytes` at `offset`, or an error naming the folder (a full disk says so).
    Result<void> WriteAt(std::uint64_t offset, std::span<const std::byte> bytes);
    Result<void> ReadAt(std::uint64_t offset, std::span<std::byte> bytes) const;
    const std::filesystem::path& Folder() const { return folder_; }

private:
    TemporaryFile(int fd, std::filesystem::path folder) : fd_(fd), folder_(std::move(folder)) {}
    int fd_ = -1;
    std::filesystem::path folder_;
};

}  // namespace lucent::io
