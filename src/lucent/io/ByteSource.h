#pragma once
// Bytes of a file by offset, either from memory (tests, fuzzers, mapped files) or read
// from the file in large blocks with pread. The binary readers decode fixed-size records
// block by block from here: on virtual machines where every page fault traps (as on
// ours), pread into one reused buffer is ~5x faster than touching a fresh mapping.
//
// View is not thread safe (a view stays valid until the next View call); ViewInto is, as
// each caller brings its own buffer.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lucent/core/Result.h"

namespace lucent::io {

class ByteSource {
public:
    static ByteSource Memory(std::span<const std::uint8_t> bytes);
    // Errors read "path: cannot open (reason)".
    static Result<ByteSource> File(const std::filesystem::path& path);

    ByteSource(ByteSource&& other) noexcept;
    ByteSource& operator=(ByteSource&& other) noexcept;
    ByteSource(const ByteSource&) = delete;
    ByteSource& operator=(const ByteSource&) = delete;
    ~ByteSource();

    std::uint64_t Size() const { return size_; }
    // Read from a file (else the bytes are in memory and views cost nothing).
    bool FromFile() const { return fd_ >= 0; }
    // Bytes [offset, offset + n), or an error naming the range when it lies past the end
    // or the read fails. `name` prefixes the message.
    Result<std::span<const std::uint8_t>> View(std::uint64_t offset, std::size_t n, const std::string& name);
    // The same bytes, read into `scratch` (grown only when too small) when they come from a
    // file; a memory source returns them in place. Safe to call from several threads.
    Result<std::span<const std::uint8_t>> ViewInto(std::uint64_t offset, std::size_t n, std::vector<std::uint8_t>& scratch,
                                                   const std::string& name) const;

private:
    ByteSource() = default;
    std::span<const std::uint8_t> memory_;
    int fd_ = -1;
    std::uint64_t size_ = 0;
    std::vector<std::uint8_t> buffer_;
};

// Records per block when streaming fixed-size records: about 8 MiB of file.
constexpr std::size_t BlockRecords(std::size_t recordBytes) {
    return std::max<std::size_t>(1, (std::size_t(8) << 20) / std::max<std::size_t>(1, recordBytes));
}

}  // namespace lucent::io
