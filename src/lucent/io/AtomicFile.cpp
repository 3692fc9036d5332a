#include "lucent/io/AtomicFile.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include "lucent/io/PositionalIo.h"

namespace lucent::io {
namespace {

constexpr std::size_t kBufferBytes = std::size_t(1) << 20;

std::string Describe(const std::filesystem::path& path, std::string_view what, int error) {
    return path.string() + ": " + std::string(what) + " (" + std::strerror(error) + ")";
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, std::filesystem::path temporary, int fd)
    : target_(std::move(target)), temporary_(std::move(temporary)), fd_(fd) {
    buffer_.reserve(kBufferBytes);
}

Result<AtomicFile> AtomicFile::Create(const std::filesystem::path& target) {
    if (target.filename().empty()) return Fail(target.string() + ": not a file name");
    // A name unique to this process and call; O_EXCL makes a clash an error, not a
    // shared file. Mode 0666 lets the umask decide the final permissions.
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path dir = target.parent_path();
    for (int attempt = 0; attempt < 16; ++attempt) {
        std::string name = target.filename().string();
        name.push_back('.');
        name += std::to_string(::getpid());
        name.push_back('.');
        name += std::to_string(counter.fetch_add(1));
        name += ".tmp";
        name.insert(name.begin(), '.');  // hidden: ".scan.ply.1234.0.tmp"
        std::filesystem::path temporary = dir.empty() ? std::filesystem::path(name) : dir / name;
        const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) return AtomicFile(target, std::move(temporary), fd);
        if (errno != EEXIST) return Fail(Describe(target, "cannot create a temporary file beside it", errno));
    }
    return Fail(target.string() + ": cannot find a free temporary file name beside it");
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : target_(std::move(other.target_)), temporary_(std::move(other.temporary_)), fd_(other.fd_),
      buffer_(std::move(other.buffer_)) {
    other.fd_ = -1;
}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        Abandon();
        target_ = std::move(other.target_);
        temporary_ = std::move(other.temporary_);
        fd_ = other.fd_;
        buffer_ = std::move(other.buffer_);
        other.fd_ = -1;
    }
    return *this;
}

AtomicFile::~AtomicFile() { Abandon(); }

void AtomicFile::Abandon() {
    if (fd_ < 0) return;
    ::close(fd_);
    ::unlink(temporary_.c_str());
    fd_ = -1;
}

Result<void> AtomicFile::Flush() {
    LUCENT_TRY(WriteAll(buffer_));
    buffer_.clear();
    return {};
}

Result<void> AtomicFile::WriteAll(std::span<const std::byte> bytes) {
    const std::byte* data = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t written = ::write(fd_, data, left);
        if (written < 0) {
            if (errno == EINTR) continue;
            const int error = errno;
            Abandon();
            return Fail(Describe(target_, "cannot write", error));
        }
        data += written;
        left -= std::size_t(written);
    }
    return {};
}

Result<void> AtomicFile::Write(std::span<const std::byte> bytes) {
    if (fd_ < 0) return Fail(target_.string() + ": write after a failed or finished write");
    if (buffer_.size() + bytes.size() > kBufferBytes) {
        LUCENT_TRY(Flush());
        if (bytes.size() >= kBufferBytes) {  // large blocks skip the copy
            return WriteAll(bytes);
        }
    }
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
    return {};
}

Result<void> AtomicFile::WriteAt(std::uint64_t offset, std::span<const std::byte> bytes) {
    if (fd_ < 0) return Fail(target_.string() + ": write after a failed or finished write");
    LUCENT_TRY(Flush());
    const PositionalIo io = WriteFullyAt(fd_, bytes.data(), bytes.size(), offset);
    if (io.Complete(bytes.size())) return {};
    Abandon();
    return Fail(Describe(target_, "cannot write", io.error ? io.error : EIO));  // EIO: a write that made no progress
}

Result<void> AtomicFile::Commit() {
    if (fd_ < 0) return Fail(target_.string() + ": commit after a failed or finished write");
    LUCENT_TRY(Flush());
    if (::close(fd_) != 0) {
        const int error = errno;
        fd_ = -1;
        ::unlink(temporary_.c_str());
        return Fail(Describe(target_, "cannot write", error));
    }
    fd_ = -1;
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary_.c_str());
        return Fail(Describe(target_, "cannot replace", error));
    }
    return {};
}

}  // namespace lucent::io
