// LAZ files that lie or break: each gives a one-line error naming the file (or, where
// LASzip also reads on, a warning and the points), never a crash, hang or an allocation
// sized by the lie.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasTranscode.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/laz/ChunkTable.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

template <class T>
void Put(std::vector<std::uint8_t>& b, std::size_t at, T v) {
    std::memcpy(b.data() + at, &v, sizeof(T));
}
template <class T>
T Get(const std::vector<std::uint8_t>& b, std::size_t at) {
    T v;
    std::memcpy(&v, b.data() + at, sizeof(T));
    return v;
}

// A LAZ of format 1 with 120,000 points in three chunks, written by Lucent.
const std::vector<std::uint8_t>& GoodLaz() {
    static const std::vector<std::uint8_t> bytes = [] {
        PointCloud cloud;
        const std::size_t n = 120000;
        cloud.Resize(n);
        cloud.attributes.emplace_back("gps_time", ScalarType::Float64, n);
        std::mt19937 rng(1);
        for (std::size_t i = 0; i < n; ++i) {
            cloud.x[i] = float(i % 1000) * 0.05f;
            cloud.y[i] = float(i / 1000) * 0.05f;
            cloud.z[i] = float(rng() % 100) * 0.01f;
            cloud.attributes[0].Set(i, 1000.0 + double(i) * 1e-5);
        }
        const fs::path path = fs::path(::testing::TempDir()) / "good.laz";
        EXPECT_TRUE(WriteLaz(cloud, path, {}));
        std::ifstream in(path, std::ios::binary);
        return std::vector<std::uint8_t>{std::istreambuf_iterator<char>(in), {}};
    }();
    return bytes;
}

struct Outcome {
    Result<PointCloud> cloud;
    std::vector<std::string> warnings;
};
Outcome Read(const std::vector<std::uint8_t>& bytes) {
    std::vector<std::string> warnings;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warnings.emplace_back(w); };
    auto cloud = DecodeLas(bytes, "bad.laz", options);
    return {std::move(cloud), std::move(warnings)};
}
std::string ErrorOf(const std::vector<std::uint8_t>& bytes) {
    auto r = Read(bytes);
    return r.cloud ? std::string("no error") : r.cloud.error();
}

std::uint32_t PointDataOffset(const std::vector<std::uint8_t>& b) { return Get<std::uint32_t>(b, 96); }
// Where the LASzip VLR's data starts: it is the only VLR of a cloud without a
// coordinate system, after the 227-byte LAS 1.2 header and its 54-byte VLR header.
constexpr std::size_t kLaszipData = 227 + 54;

TEST(LazHostile, TheGoodFileReads) {
    auto r = Read(GoodLaz());
    ASSERT_TRUE(r.cloud) << r.cloud.error();
    EXPECT_EQ(r.cloud->Size(), 120000u);
    EXPECT_TRUE(r.warnings.empty());
}

TEST(LazHostile, ATruncatedFileNamesTheChunk) {
    std::vector<std::uint8_t> b = GoodLaz();
    b.resize(b.size() * 2 / 3);
    auto r = Read(b);
    ASSERT_FALSE(r.cloud);
    EXPECT_TRUE(r.cloud.error().starts_with("bad.laz: chunk ")) << r.cloud.error();
    EXPECT_NE(r.cloud.error().find("truncated"), std::string::npos) << r.cloud.error();
    ASSERT_EQ(r.warnings.size(), 1u);  // the table went with the tail: read in sequence
    EXPECT_NE(r.warnings[0].find("reading the chunks in sequence"), std::string::npos) << r.warnings[0];
}

TEST(LazHostile, AChunkTablePositionPastTheEndFallsBackToSequentialReading) {
    for (std::int64_t position : {std::int64_t(1) << 40, std::int64_t(100)}) {  // past the end; backwards
        std::vector<std::uint8_t> b = GoodLaz();
        Put<std::int64_t>(b, PointDataOffset(b), position);
        auto r = Read(b);
        ASSERT_TRUE(r.cloud) << r.cloud.error();
        EXPECT_EQ(r.cloud->Size(), 120000u);
        ASSERT_EQ(r.warnings.size(), 1u);
        EXPECT_EQ(r.warnings[0], "bad.laz: chunk table position " + std::to_string(position) + " lies outside " +
                                     std::to_string(PointDataOffset(b) + 8) + ".." + std::to_string(b.size() - 8) +
                                     "; reading the chunks in sequence");
    }
}

TEST(LazHostile, AChunkTableWhoseChunksRunPastItIsAnError) {
    std::vector<std::uint8_t> b = GoodLaz();
    const auto tableAt = std::size_t(Get<std::int64_t>(b, PointDataOffset(b)));
    // Re-code the table with a first chunk far longer than the data before the table.
    const std::vector<std::uint64_t> sizes = {tableAt * 2, 10, 10}, counts = {50000, 50000, 20000};
    const std::vector<std::uint8_t> table = laz::EncodeChunkTable(sizes, counts, false);
    b.resize(tableAt);
    b.insert(b.end(), table.begin(), table.end());
    EXPECT_EQ(ErrorOf(b), "bad.laz: chunk table: chunk 0 of 3 (" + std::to_string(tableAt * 2) + " bytes from " +
                              std::to_string(PointDataOffset(b) + 8) + ") ends past the chunk table at " + std::to_string(tableAt));
}

TEST(LazHostile, AHeaderCountTheChunksDoNotHoldIsAnError) {
    std::vector<std::uint8_t> b = GoodLaz();
    Put<std::uint32_t>(b, 107, 0xFFFFFFFFu);  // must not allocate by this count
    EXPECT_EQ(ErrorOf(b), "bad.laz: chunk table: 3 chunks of 50000 points do not fit the header's 4294967295 points");
    // One point more than written fits the chunk count; decoding the last chunk shows it.
    b = GoodLaz();
    Put<std::uint32_t>(b, 107, 120001);
    const std::string error = ErrorOf(b);
    EXPECT_TRUE(error.starts_with("bad.laz: chunk 2 of 3 (from byte ")) << error;
    EXPECT_NE(error.find("decoding its 20001 points took"), std::string::npos) << error;
}

TEST(LazHostile, UnknownItemsAndVersionsAreNamed) {
    std::vector<std::uint8_t> b = GoodLaz();
    const std::size_t items = kLaszipData + 34;
    Put<std::uint16_t>(b, items + 6, 99);  // second item (GPSTIME11) becomes type 99
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR: item type 99 version 2 of 8 bytes is not supported by the pointwise compressor");
    b = GoodLaz();
    Put<std::uint16_t>(b, items + 4, 7);  // POINT10 version 7
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR: item POINT10 version 7 of 20 bytes is not supported by the pointwise compressor");
}

TEST(LazHostile, AVlrContradictingTheHeaderIsAnError) {
    std::vector<std::uint8_t> b = GoodLaz();
    Put<std::uint16_t>(b, kLaszipData + 34 + 6 + 2, 9);  // GPSTIME11 of 9 bytes
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR items add up to 29-byte records, header says 28");
    b = GoodLaz();
    b[104] = 0x83;  // format 3 (34-byte records) while the items code format 1
    Put<std::uint16_t>(b, 105, 34);
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR items add up to 28-byte records, header says 34");
    b = GoodLaz();
    Put<std::uint16_t>(b, kLaszipData + 32, 200);  // 200 items in a 46-byte record
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR lists 200 items but has room for 2");
    b = GoodLaz();
    Put<std::uint16_t>(b, kLaszipData, 9);
    EXPECT_EQ(ErrorOf(b), "bad.laz: LASzip VLR: unknown compressor 9");
}

TEST(LazHostile, GarbledChunksNeverCrash) {
    std::mt19937 rng(4);
    const std::vector<std::uint8_t>& good = GoodLaz();
    const std::size_t from = PointDataOffset(good) + 8 + 28;  // past the first raw point
    int errors = 0;
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<std::uint8_t> b = good;
        const std::size_t at = from + rng() % 2000;
        for (std::size_t i = at; i < at + 1 + rng() % 64; ++i) b[i] = std::uint8_t(rng());
        auto r = Read(b);
        if (!r.cloud) {
            ++errors;
            EXPECT_TRUE(r.cloud.error().starts_with("bad.laz: ")) << r.cloud.error();
        } else {
            EXPECT_EQ(r.cloud->Size(), 120000u);
        }
    }
    (void)errors;  // garbled bytes may still decode (to other points), as in LASzip
}

}  // namespace
}  // namespace lucent::io
