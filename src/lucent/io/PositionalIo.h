#pragma once
// Reading and writing a whole range of a file at an offset (pread / pwrite), retrying
// the calls a signal interrupts and the short ones, so callers see one outcome per
// range and word their own error.
#include <cstddef>
#include <cstdint>

namespace lucent::io {

struct PositionalIo {
    std::size_t done = 0;  // bytes moved before the range ended or failed
    int error = 0;         // errno of the failing call; 0 with done short: the file ended (or a write made no progress)
    bool Complete(std::size_t n) const { return error == 0 && done == n; }
};

PositionalIo ReadFullyAt(int fd, std::byte* bytes, std::size_t n, std::uint64_t offset);
PositionalIo WriteFullyAt(int fd, const std::byte* bytes, std::size_t n, std::uint64_t offset);

}  // namespace lucent::io
