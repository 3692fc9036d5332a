// Every reader given a header that promises far more points than its bytes hold: it
// must answer without allocating for the promise (AllocationProbe records the largest
// single allocation of this test binary).
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "AllocationProbe.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/PcdReader.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/io/TextReaders.h"

namespace lucent::io {
namespace {

std::span<const std::uint8_t> Bytes(std::string_view s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

constexpr std::size_t kSmall = std::size_t(1) << 20;

TEST(LyingHeaders, AsciiPcdReservesForItsBytesNotItsPointsLine) {
    test::ResetLargestAllocation();
    auto cloud = DecodePcd(Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1000000000000\nDATA ascii\n1 2 3\n"), "t.pcd", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 1u);
    EXPECT_LT(test::LargestAllocation(), kSmall);
}

TEST(LyingHeaders, PtsReservesForItsBytesNotItsCountLine) {
    test::ResetLargestAllocation();
    auto cloud = DecodePts(Bytes("1000000000000\n1 2 3\n"), "t.pts", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 1u);
    EXPECT_LT(test::LargestAllocation(), kSmall);
}

TEST(LyingHeaders, PtxReservesForItsBytesNotItsGrid) {
    test::ResetLargestAllocation();
    auto cloud = DecodePtx(Bytes("1000000\n1000000\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 0.5\n"),
                           "t.ptx", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 1u);
    EXPECT_LT(test::LargestAllocation(), kSmall);
}

TEST(LyingHeaders, SpbrReservesForItsBytesNotNumParticles) {
    test::ResetLargestAllocation();
    auto ascii = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/NumParticles 1000000000000\n1 2 3\n"), "t.spbr", {});
    ASSERT_TRUE(ascii) << ascii.error();
    auto binary = DecodeSpbr(Bytes("#/SPBR_Binary_Data\n#/NumParticles 1000000000000\n#/EndHeader\n"), "t.spbr", {});
    ASSERT_TRUE(binary) << binary.error();
    EXPECT_EQ(binary->cloud.Size(), 0u);
    EXPECT_LT(test::LargestAllocation(), kSmall);
}

TEST(LyingHeaders, LasFailsBeforeAllocatingForItsCount) {
    std::string las(375, '\0');
    std::memcpy(las.data(), "LASF", 4);
    las[24] = 1, las[25] = 4, las[94] = char(375 & 0xFF), las[95] = char(375 >> 8), las[96] = char(375 & 0xFF), las[97] = char(375 >> 8);
    las[104] = 6, las[105] = 30;
    const double scale = 0.01;
    for (int a = 0; a < 3; ++a) std::memcpy(las.data() + 131 + 8 * a, &scale, 8);
    const std::uint64_t count = 1000000000000ull;
    std::memcpy(las.data() + 247, &count, 8);
    test::ResetLargestAllocation();
    auto cloud = DecodeLas(Bytes(las), "t.las", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "t.las: header promises 1000000000000 points, file ends after 0");
    EXPECT_LT(test::LargestAllocation(), kSmall);
}

}  // namespace
}  // namespace lucent::io
