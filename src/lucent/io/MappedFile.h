#pragma once
// A read-only memory map of a whole file, for readers that decode straight from the
// page cache (no copy, no line-by-line stream). The kernel reads ahead and drops pages
// behind a sequential scan, so a file larger than memory still streams.
//
// The bytes live as long as the MappedFile. If another process truncates the file while
// it is mapped, touching the lost pages raises SIGBUS; readers accept that risk, as
// every mmap-based tool does.
#include <cstddef>
#include <filesystem>
#include <span>

#include "lucent/core/Result.h"

namespace lucent::io {

class MappedFile {
public:
    // Errors name the file: "scan.ply: cannot open (No such file or directory)".
    static Result<MappedFile> Open(const std::filesystem::path& path);

    MappedFile(MappedFile&& other) noexcept;
    MappedFile& operator=(MappedFile&& other) noexcept;
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile();

    std::span<const std::byte> Bytes() const { return {data_, size_}; }
    std::size_t Size() const { return size_; }
    // Drops the resident pages of bytes [offset, offset + size) (a pass has read them),
    // so that a pass over a file larger than memory keeps its RSS small. The bytes stay
    // readable (the kernel reads them again on access).
    void Release(std::size_t offset, std::size_t size) const;

private:
    MappedFile(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
    void Unmap();

    const std::byte* data_ = nullptr;  // null for an empty file
    std::size_t size_ = 0;
};

}  // namespace lucent::io
