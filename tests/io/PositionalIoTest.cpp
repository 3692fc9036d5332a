#include "lucent/io/PositionalIo.h"

#include <cerrno>
#include <cstring>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "TestFiles.h"
#include "lucent/io/ByteSource.h"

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

// ViewInto is what the LAZ reader's threads call at once, each with its own buffer.
TEST(ByteSource, ViewIntoReadsRangesFromSeveralThreadsEachIntoItsOwnBuffer) {
    const auto path = test::TestDir() / "byte_source.bin";
    std::vector<std::uint8_t> data(1 << 20);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::uint8_t(i * 131 + (i >> 8));
    {
        const int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0600);
        ASSERT_GE(fd, 0);
        ASSERT_TRUE(WriteFullyAt(fd, reinterpret_cast<const std::byte*>(data.data()), data.size(), 0).Complete(data.size()));
        ::close(fd);
    }
    auto source = ByteSource::File(path);
    ASSERT_TRUE(source) << source.error();
    const ByteSource& shared = *source;
    constexpr int kThreads = 4, kReads = 200;
    std::vector<int> mismatches(kThreads, 0);
    std::vector<std::thread> team;
    for (int t = 0; t < kThreads; ++t)
        team.emplace_back([&, t] {
            std::vector<std::uint8_t> scratch;
            for (int r = 0; r < kReads; ++r) {
                const std::size_t offset = std::size_t(t * 7919 + r * 4099) % (data.size() - 5000), n = 1000 + std::size_t(r * 17 % 4000);
                auto bytes = shared.ViewInto(offset, n, scratch, "byte_source.bin");
                if (!bytes || bytes->size() != n || !std::equal(bytes->begin(), bytes->end(), data.begin() + std::ptrdiff_t(offset)))
                    ++mismatches[std::size_t(t)];
            }
        });
    for (std::thread& t : team) t.join();
    EXPECT_EQ(mismatches, std::vector<int>(kThreads, 0));

    // Past the end: an error naming the file and the range; nothing read.
    std::vector<std::uint8_t> scratch;
    auto beyond = shared.ViewInto(data.size() - 10, 11, scratch, "byte_source.bin");
    ASSERT_FALSE(beyond);
    EXPECT_EQ(beyond.error(), "byte_source.bin: 11 bytes at offset 1048566 lie past the end (1048576 bytes)");
    EXPECT_TRUE(scratch.empty());

    // From memory: the bytes in place, the buffer untouched.
    const ByteSource memory = ByteSource::Memory(data);
    auto inPlace = memory.ViewInto(100, 50, scratch, "memory");
    ASSERT_TRUE(inPlace);
    EXPECT_EQ(inPlace->data(), data.data() + 100);
    EXPECT_TRUE(scratch.empty());
}

}  // namespace
}  // namespace lucent::io
