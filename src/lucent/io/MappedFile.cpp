#include "lucent/io/MappedFile.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace lucent::io {
namespace {

Error SystemError(const std::filesystem::path& path, const char* what, int error) {
    return Fail(path.string() + ": " + what + " (" + std::strerror(error) + ")");
}

}  // namespace

Result<MappedFile> MappedFile::Open(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return SystemError(path, "cannot open", errno);
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error = errno;
        ::close(fd);
        return SystemError(path, "cannot stat", error);
    }
    if (!S_ISREG(info.st_mode)) {
        ::close(fd);
        return Fail(path.string() + ": not a regular file");
    }
    const std::size_t size = std::size_t(info.st_size);
    if (size == 0) {  // mmap rejects length 0
        ::close(fd);
        return MappedFile(nullptr, 0);
    }
    void* data = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    const int error = errno;
    ::close(fd);  // the mapping keeps the file referenced
    if (data == MAP_FAILED) return SystemError(path, "cannot map", error);
    ::madvise(data, size, MADV_SEQUENTIAL);
    return MappedFile(static_cast<const std::byte*>(data), size);
}

void MappedFile::Release(std::size_t offset, std::size_t size) const {
    if (!data_ || offset >= size_) return;
    const std::size_t page = std::size_t(::sysconf(_SC_PAGESIZE));
    const std::size_t begin = (offset + page - 1) / page * page;  // whole pages inside the range only
    const std::size_t end = std::min(size_, offset + size) / page * page;
    if (end > begin) ::madvise(const_cast<std::byte*>(data_) + begin, end - begin, MADV_DONTNEED);
}

MappedFile::MappedFile(MappedFile&& other) noexcept : data_(other.data_), size_(other.size_) {
    other.data_ = nullptr;
    other.size_ = 0;
}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
    if (this != &other) {
        Unmap();
        data_ = other.data_;
        size_ = other.size_;
        other.data_ = nullptr;
        other.size_ = 0;
    }
    return *this;
}

MappedFile::~MappedFile() { Unmap(); }

void MappedFile::Unmap() {
    if (data_) ::munmap(const_cast<std::byte*>(data_), size_);
    data_ = nullptr;
    size_ = 0;
}

}  // namespace lucent::io
