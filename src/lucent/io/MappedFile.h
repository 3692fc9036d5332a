#pragma once
// A read-only memory map of a whole file. Readers decode straight from the mapped pages:
// nothing is copied into the heap, and the kernel reads ahead as the decoder streams.
// Move-only; the bytes live as long as the MappedFile.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Result.h"

namespace lucent::io {

class MappedFile {
public:
    // Errors read "path: cannot open (No such file or directory)".
    static Result<MappedFile> Open(const std::filesystem::path& path);

    MappedFile() = default;
    MappedFile(MappedFile&& other) noexcept;
    MappedFile& operator=(MappedFile&& other) noexcept;
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile();

    std::span<const std::uint8_t> Bytes() const { return {data_, size_}; }

private:
    const std::uint8_t* data_ = nullptr;
    std::size_t size_ = 0;
};

// The file's name for error messages: "scan.las" style, as the user typed it.
inline std::string DisplayName(const std::filesystem::path& path) { return path.string(); }

}  // namespace lucent::io
