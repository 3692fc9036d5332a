#include "lucent/io/PositionalIo.h"

#include <cerrno>

#include <unistd.h>

namespace lucent::io {
namespace {

template <class Call>
PositionalIo Fully(std::size_t n, std::uint64_t offset, Call call) {
    PositionalIo io;
    while (io.done < n) {
        const ssize_t moved = call(io.done, off_t(offset + io.done));
        if (moved < 0 && errno == EINTR) continue;
        if (moved < 0) io.error = errno;
        if (moved <= 0) break;
        io.done += std::size_t(moved);
    }
    return io;
}

}  // namespace

PositionalIo ReadFullyAt(int fd, std::byte* bytes, std::size_t n, std::uint64_t offset) {
    return Fully(n, offset, [&](std::size_t done, off_t at) { return ::pread(fd, bytes + done, n - done, at); });
}

PositionalIo WriteFullyAt(int fd, const std::byte* bytes, std::size_t n, std::uint64_t offset) {
    return Fully(n, offset, [&](std::size_t done, off_t at) { return ::pwrite(fd, bytes + done, n - done, at); });
}

}  // namespace lucent::io
