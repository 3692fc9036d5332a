#include "lucent/io/TemporaryFile.h"

#include "lucent/io/PositionalIo.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

namespace lucent::io {
namespace {

std::string Reason() { return std::strerror(errno); }

}  // namespace

Result<TemporaryFile> TemporaryFile::Create(const std::filesystem::path& folder) {
    const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
#ifdef O_TMPFILE
    if (const int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600); fd >= 0) return TemporaryFile(fd, dir);
    // Some file systems lack O_TMPFILE: a named file, unlinked at once.
#endif
    std::string name = (dir / "lucent-spill-XXXXXX").string();
    const int fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd < 0) return Fail(fmt::format("{}: cannot create a temporary file ({})", dir.string(), Reason()));
    ::unlink(name.c_str());
    return TemporaryFile(fd, dir);
}

TemporaryFile::~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
}

TemporaryFile::TemporaryFile(TemporaryFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), folder_(std::move(other.folder_)) {}

TemporaryFile& TemporaryFile::operator=(TemporaryFile&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = std::exchange(other.fd_, -1);
        folder_ = std::move(other.folder_);
    }
    return *this;
}

Result<void> TemporaryFile::WriteAt(std::uint64_t offset, std::span<const std::byte> bytes) {
    const PositionalIo io = WriteFullyAt(fd_, bytes.data(), bytes.size(), offset);
    if (io.Complete(bytes.size())) return {};
    return Fail(fmt::format("{}: cannot write a temporary file ({})", folder_.string(),
                            io.error ? std::strerror(io.error) : "no progress"));
}

Result<void> TemporaryFile::ReadAt(std::uint64_t offset, std::span<std::byte> bytes) const {
    const PositionalIo io = ReadFullyAt(fd_, bytes.data(), bytes.size(), offset);
    if (io.Complete(bytes.size())) return {};
    return Fail(fmt::format("{}: cannot read back a temporary file ({})", folder_.string(),
                            io.error ? std::strerror(io.error) : "it is shorter than written"));
}

}  // namespace lucent::io
