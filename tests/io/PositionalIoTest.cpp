#include "lucent/io/PositionalIo.h"

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "TestFiles.h"

namespace lucent::io {
namespace {

std::vector<std::byte> Bytes(const char* text) {
    std::vector<std::byte> b(std::strlen(text));
    std::memcpy(b.data(), text, b.size());
    return b;
}

TEST(PositionalIo, WritesAndReadsBackARangeAtAnOffset) {
    const auto path = test::TestDir() / "positional.bin";
    const int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_RDWR, 0600);
    ASSERT_GE(fd, 0);
    const std::vector<std::byte> data = Bytes("positional");
    const PositionalIo wrote = WriteFullyAt(fd, data.data(), data.size(), 6);
    EXPECT_TRUE(wrote.Complete(data.size()));
    std::vector<std::byte> back(data.size());
    const PositionalIo read = ReadFullyAt(fd, back.data(), back.size(), 6);
    EXPECT_TRUE(read.Complete(back.size()));
    EXPECT_EQ(back, data);
    // Past the end: the bytes there were, no error, not complete.
    std::vector<std::byte> beyond(8);
    const PositionalIo shortRead = ReadFullyAt(fd, beyond.data(), beyond.size(), 12);
    EXPECT_EQ(shortRead.done, 4u);
    EXPECT_EQ(shortRead.error, 0);
    EXPECT_FALSE(shortRead.Complete(beyond.size()));
    ::close(fd);
    // A closed descriptor: the call's errno.
    const PositionalIo bad = ReadFullyAt(fd, back.data(), back.size(), 0);
    EXPECT_EQ(bad.error, EBADF);
    EXPECT_EQ(bad.done, 0u);
}

}  // namespace
}  // namespace lucent::io
