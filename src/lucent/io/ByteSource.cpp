#include "lucent/io/ByteSource.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "lucent/io/PositionalIo.h"

namespace lucent::io {

ByteSource ByteSource::Memory(std::span<const std::uint8_t> bytes) {
    ByteSource s;
    s.memory_ = bytes;
    s.size_ = bytes.size();
    return s;
}

Result<ByteSource> ByteSource::File(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Fail(path.string() + ": cannot open (" + std::strerror(errno) + ")");
    struct stat info {};
    if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
        ::close(fd);
        return Fail(path.string() + ": not a regular file");
    }
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
    ByteSource s;
    s.fd_ = fd;
    s.size_ = std::uint64_t(info.st_size);
    return s;
}

ByteSource::ByteSource(ByteSource&& other) noexcept
    : memory_(other.memory_), fd_(std::exchange(other.fd_, -1)), size_(other.size_), buffer_(std::move(other.buffer_)) {}

ByteSource& ByteSource::operator=(ByteSource&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        memory_ = other.memory_, fd_ = std::exchange(other.fd_, -1), size_ = other.size_, buffer_ = std::move(other.buffer_);
    }
    return *this;
}

ByteSource::~ByteSource() {
    if (fd_ >= 0) ::close(fd_);
}

Result<std::span<const std::uint8_t>> ByteSource::View(std::uint64_t offset, std::size_t n, const std::string& name) {
    return ViewInto(offset, n, buffer_, name);
}

Result<std::span<const std::uint8_t>> ByteSource::ViewInto(std::uint64_t offset, std::size_t n, std::vector<std::uint8_t>& scratch,
                                                           const std::string& name) const {
    if (offset > size_ || n > size_ - offset)
        return Fail(name + ": " + std::to_string(n) + " bytes at offset " + std::to_string(offset) + " lie past the end (" +
                    std::to_string(size_) + " bytes)");
    if (fd_ < 0) return memory_.subspan(std::size_t(offset), n);
    if (scratch.size() < n) scratch.resize(n);
    const PositionalIo io = ReadFullyAt(fd_, reinterpret_cast<std::byte*>(scratch.data()), n, offset);
    if (!io.Complete(n))
        return Fail(name + ": read failed at offset " + std::to_string(offset + io.done) + " (" +
                    (io.error ? std::strerror(io.error) : "file shrank while reading") + ")");
    return std::span<const std::uint8_t>(scratch.data(), n);
}

}  // namespace lucent::io
