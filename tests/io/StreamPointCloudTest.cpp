// io::StreamPointCloud: the blocks of a pass, concatenated, are the whole read, column
// for column (positions, origin, colour, normals, attributes), for PLY, LAS, LAZ and
// the text formats.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>

#include <gtest/gtest.h>

#include "TestFiles.h"
#include "lucent/io/LasFormat.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/TextReaders.h"
#include "lucent/io/laz/LazChunkReader.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

// A scan-like cloud far from the origin (LAS offsets matter), with 16-bit-range colour,
// normals and an intensity column, large enough for several blocks.
PointCloud ScanLikeCloud(std::size_t n) {
    PointCloud cloud;
    cloud.origin = Eigen::Vector3d(512000, 4100000, 80);
    cloud.Resize(n);
    cloud.rgba.resize(n);
    cloud.nx.resize(n), cloud.ny.resize(n), cloud.nz.resize(n);
    cloud.attributes.emplace_back("intensity", ScalarType::UInt16, n);
    std::mt19937 rng(7);
    for (std::size_t i = 0; i < n; ++i) {
        cloud.x[i] = float(rng() % 100000) * 1e-3f, cloud.y[i] = float(rng() % 100000) * 1e-3f;
        cloud.z[i] = float(rng() % 10000) * 1e-3f;
        cloud.rgba[i] = PackRgb(std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng()));
        const float a = float(rng() % 6283) * 1e-3f;
        cloud.nx[i] = std::cos(a) * 0.6f, cloud.ny[i] = std::sin(a) * 0.6f, cloud.nz[i] = 0.8f;
        cloud.attributes[0].As<std::uint16_t>()[i] = std::uint16_t(rng());
    }
    return cloud;
}

// Every column of `got` equals the whole read's (`want`), attributes by name and order.
void ExpectSameCloud(const PointCloud& got, const PointCloud& want) {
    EXPECT_EQ(got.origin, want.origin);
    EXPECT_EQ(got.x, want.x);
    EXPECT_EQ(got.y, want.y);
    EXPECT_EQ(got.z, want.z);
    EXPECT_EQ(got.rgba, want.rgba);
    EXPECT_EQ(got.nx, want.nx);
    EXPECT_EQ(got.ny, want.ny);
    EXPECT_EQ(got.nz, want.nz);
    ASSERT_EQ(got.attributes.size(), want.attributes.size());
    for (std::size_t a = 0; a < want.attributes.size(); ++a) {
        EXPECT_EQ(got.attributes[a].name, want.attributes[a].name);
        EXPECT_TRUE(got.attributes[a].values == want.attributes[a].values) << want.attributes[a].name;
    }
}

PointCloud Concatenate(const fs::path& path, std::size_t& blocks) {
    PointCloud all;
    blocks = 0;
    auto streamed = StreamPointCloud(path, {}, [&](const PointCloud& block, std::uint64_t first) -> Result<void> {
        EXPECT_EQ(first, all.Size());
        if (blocks++ == 0) all = block;
        else all.Append(block);
        return {};
    });
    EXPECT_TRUE(streamed) << streamed.error();
    return all;
}

// The records [first, end) of a file (an MPI rank's share) are the whole read's points
// [first, end), numbered as in the file, with its origin and colour depth; ranges that
// tile the file give every point once.
TEST(StreamPointCloud, ARecordRangeIsThatPartOfTheWholeRead) {
    const fs::path dir = test::TestDir();
    const PointCloud cloud = ScanLikeCloud(600000);
    for (const char* name : {"range.ply", "range.las", "range.laz"}) {
        SCOPED_TRACE(name);
        const fs::path path = dir / name;
        ASSERT_TRUE(WritePointCloud(cloud, path, {}));
        auto whole = ReadPointCloud(path, {});
        ASSERT_TRUE(whole) << whole.error();
        const std::uint64_t n = whole->Size();
        // Three uneven parts, one of them empty, and a range past the end.
        const std::uint64_t cuts[][2] = {{0, 123457}, {123457, 123457}, {123457, 500001}, {500001, n}, {n - 5, n + 100}};
        for (const auto& [first, end] : cuts) {
            ReadOptions options;
            options.firstRecord = first, options.endRecord = end;
            std::uint64_t next = first;
            Result<void> streamed = StreamPointCloud(path, options, [&](const PointCloud& block, std::uint64_t at) -> Result<void> {
                EXPECT_EQ(at, next);
                EXPECT_EQ(block.origin, whole->origin);
                for (std::size_t i = 0; i < block.Size(); ++i) {
                    const std::size_t w = std::size_t(at + i);
                    if (block.x[i] != whole->x[w] || block.z[i] != whole->z[w] || block.rgba[i] != whole->rgba[w] ||
                        block.ny[i] != whole->ny[w])
                        return Fail("point " + std::to_string(w) + " differs");
                }
                next += block.Size();
                return {};
            });
            ASSERT_TRUE(streamed) << streamed.error();
            EXPECT_EQ(next, std::min(end, n)) << first << ".." << end;
        }
    }
}

// A rank's share of a LAZ file decodes only the chunks that hold its points: the sink
// sees exactly those chunks, and a chunk before the range may even be corrupt.
TEST(StreamPointCloud, ALazRecordRangeDecodesOnlyItsChunks) {
    const fs::path path = test::TestDir() / "chunks.laz";
    ASSERT_TRUE(WritePointCloud(ScanLikeCloud(600000), path, {}));  // 12 chunks of 50,000
    const std::string file = test::ReadBytes(path);
    std::vector<std::uint8_t> bytes(file.begin(), file.end());
    auto layout = DecodeLazLayout(bytes, "chunks.laz");
    ASSERT_TRUE(layout) << layout.error();
    const auto decode = [&](laz::PointRange range, std::vector<std::uint64_t>& firsts, std::vector<std::uint64_t>& batches) {
        ByteSource source = ByteSource::Memory(bytes);
        std::mutex seen;
        firsts.clear(), batches.clear();
        return laz::DecodeLazPoints(
            source, *layout, {}, range, "chunks.laz", [&](std::uint64_t first, std::uint64_t) { batches.push_back(first); },
            [&](std::uint64_t first, const std::uint8_t*, std::size_t) {
                const std::lock_guard lock(seen);
                firsts.push_back(first);
            },
            {}, {});
    };
    std::vector<std::uint64_t> firsts, batches;
    ASSERT_TRUE(decode({123457, 250000}, firsts, batches));
    std::sort(firsts.begin(), firsts.end());
    EXPECT_EQ(firsts, (std::vector<std::uint64_t>{100000, 150000, 200000}));
    EXPECT_EQ(batches.front(), 100000u);
    ASSERT_TRUE(decode({599999, 700000}, firsts, batches));
    EXPECT_EQ(firsts, (std::vector<std::uint64_t>{550000}));
    ASSERT_TRUE(decode({700000, 800000}, firsts, batches));  // past the end: nothing
    EXPECT_TRUE(firsts.empty());

    // Corrupt the first chunk's arithmetic-coded bytes: the whole read fails on it, the
    // range after it does not touch it.
    const std::size_t firstChunkAt = std::size_t(layout->pointDataOffset) + 8;
    for (std::size_t i = 100; i < 400; ++i) bytes[firstChunkAt + i] ^= 0x5A;
    EXPECT_FALSE(decode({}, firsts, batches));
    EXPECT_TRUE(decode({300000, 400000}, firsts, batches));
}

// The colour depth is the whole file's: a range whose colours all fit in 8 bits still
// reads them as 16-bit when a value elsewhere does not. LasColourIsSixteenBit answers for
// a range (ranks OR their answers), and a stream told the depth does not scan for it.
TEST(StreamPointCloud, TheColourDepthIsScannedOnceAndCanBeGiven) {
    const fs::path dir = test::TestDir();
    PointCloud cloud = ScanLikeCloud(600000);
    for (std::size_t i = 0; i < 400000; ++i) cloud.rgba[i] = PackRgb(0, 0, 0);  // 0 in 16 bits too
    for (const char* name : {"depth.las", "depth.laz"}) {
        SCOPED_TRACE(name);
        const fs::path path = dir / name;
        ASSERT_TRUE(WritePointCloud(cloud, path, {}));
        const auto depthOf = [&](std::uint64_t first, std::uint64_t end) {
            ReadOptions options;
            options.firstRecord = first, options.endRecord = end;
            auto sixteen = LasColourIsSixteenBit(path, options);
            EXPECT_TRUE(sixteen) << sixteen.error();
            return sixteen && *sixteen;
        };
        EXPECT_FALSE(depthOf(0, 300000));
        EXPECT_TRUE(depthOf(0, 600000));
        EXPECT_TRUE(depthOf(450000, 600000));
        EXPECT_FALSE(depthOf(100000, 400000));

        const auto colours = [&](std::optional<bool> sixteen) {
            ReadOptions options;
            options.firstRecord = 390000, options.endRecord = 410000;
            options.sixteenBitColour = sixteen;
            std::vector<std::uint32_t> rgba;
            auto streamed = StreamPointCloud(path, options, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
                rgba.insert(rgba.end(), block.rgba.begin(), block.rgba.end());
                return {};
            });
            EXPECT_TRUE(streamed) << streamed.error();
            return rgba;
        };
        const std::vector<std::uint32_t> scanned = colours(std::nullopt);
        ASSERT_EQ(scanned.size(), 20000u);
        EXPECT_EQ(scanned.back(), cloud.rgba[409999]);
        EXPECT_EQ(colours(true), scanned);
        if (fs::path(name).extension() != ".las") continue;
        // Told 8-bit, a stream reads the file so: a red of 0x1234 is then not 0x12.
        {
            auto header = ReadLasHeader(path);
            ASSERT_TRUE(header) << header.error();
            const int redAt = LasLayout::For(header->pointFormat).rgb;
            ASSERT_GE(redAt, 0);
            std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
            f.seekp(std::streamoff(header->pointDataOffset + 405000ull * header->recordLength + std::uint64_t(redAt)));
            const char red[2] = {0x34, 0x12};
            f.write(red, 2);
        }
        EXPECT_EQ(Red(colours(true)[15000]), 0x12);
        EXPECT_NE(Red(colours(false)[15000]), 0x12);
    }
}

TEST(StreamPointCloud, BlocksConcatenatedAreTheWholeRead) {
    const fs::path dir = test::TestDir();
    const PointCloud cloud = ScanLikeCloud(600000);
    for (const char* name : {"scan.ply", "scan.las", "scan.laz"}) {
        SCOPED_TRACE(name);
        const fs::path path = dir / name;
        ASSERT_TRUE(WritePointCloud(cloud, path, {}));
        auto whole = ReadPointCloud(path, {});
        ASSERT_TRUE(whole) << whole.error();
        std::size_t blocks = 0;
        const PointCloud streamed = Concatenate(path, blocks);
        EXPECT_GT(blocks, 1u);  // the file was read in parts
        ExpectSameCloud(streamed, *whole);
        EXPECT_FALSE(StreamPointCloud(path, {}, [](const PointCloud&, std::uint64_t) -> Result<void> {
            return Fail("stop");
        }));  // the visitor's failure ends the pass
    }
}

TEST(StreamPointCloud, RefusesFormatsItCannotReadInBlocks) {
    const fs::path dir = test::TestDir();
    PointCloud cloud = ScanLikeCloud(10);
    WriteOptions ascii;
    ascii.binary = false;
    ASSERT_TRUE(WritePointCloud(cloud, dir / "ascii.ply", ascii));
    auto asciiStream = StreamPointCloud(dir / "ascii.ply", {}, [](const PointCloud&, std::uint64_t) -> Result<void> { return {}; });
    ASSERT_FALSE(asciiStream);
    EXPECT_NE(asciiStream.error().find("binary PLY"), std::string::npos) << asciiStream.error();
    std::ofstream(dir / "points.pcd") << "# .PCD v0.7\n";
    auto pcd = StreamPointCloud(dir / "points.pcd", {}, [](const PointCloud&, std::uint64_t) -> Result<void> { return {}; });
    ASSERT_FALSE(pcd);
    EXPECT_NE(pcd.error().find("only from PLY, LAS, LAZ, PTS, XYZ"), std::string::npos) << pcd.error();
}

// Text scans as the whole read gives them, with what makes a text file hard to read in
// blocks: PTS count blocks whose fields change (colour and intensity only from the second
// block on, so earlier rows get the grey the whole read fills in later), 16-bit colour
// first seen near the end (every colour is then value / 256), malformed lines and
// comments; XYZ with a header line naming an attribute column.
void WriteTextScan(const fs::path& path, bool pts, std::size_t rows) {
    std::ofstream out(path);
    std::mt19937 rng(11);
    const auto coordinate = [&](double base) { return base + double(rng() % 100000) * 1e-3; };
    if (pts) {
        out << rows / 3 << "\n";
        for (std::size_t i = 0; i < rows / 3; ++i)
            out << std::fixed << coordinate(512000) << " " << coordinate(4100000) << " " << coordinate(80) << "\n";
        out << "this line is not a point\n" << rows - rows / 3 << "\n";
        for (std::size_t i = rows / 3; i < rows; ++i) {
            const unsigned top = i == rows - 7 ? 60000 : 256;  // one 16-bit value, late
            out << coordinate(512000) << " " << coordinate(4100000) << " " << coordinate(80) << " " << int(rng() % 2000) - 1000
                << " " << rng() % top << " " << rng() % 256 << " " << rng() % 256 << "\n";
        }
    } else {
        out << "X,Y,Z,Red,Green,Blue,\"M3C2 distance\"\n// a comment\n";
        for (std::size_t i = 0; i < rows; ++i) {
            out << std::fixed << coordinate(512000) << "," << coordinate(4100000) << "," << coordinate(80) << "," << rng() % 256
                << "," << rng() % 256 << "," << rng() % 256 << "," << double(rng() % 1000) * 1e-3 << "\n";
            if (i == rows / 2) out << "1,2\n";  // malformed: skipped and counted
        }
    }
}

TEST(StreamPointCloud, TextBlocksAreTheWholeRead) {
    const fs::path dir = test::TestDir();
    for (const bool pts : {true, false}) {
        const fs::path path = dir / (pts ? "scan.pts" : "scan.csv");
        SCOPED_TRACE(path.filename().string());
        WriteTextScan(path, pts, 700001);
        std::vector<std::string> wholeWarnings, streamWarnings;
        ReadOptions whole;
        whole.warn = [&](std::string_view w) { wholeWarnings.emplace_back(w); };
        auto read = ReadPointCloud(path, whole);
        ASSERT_TRUE(read) << read.error();
        ASSERT_EQ(read->Size(), 700001u);
        ReadOptions options;
        options.warn = [&](std::string_view w) { streamWarnings.emplace_back(w); };
        for (int pass = 0; pass < 2; ++pass) {  // the second pass reuses the first's schema, and warns no more
            PointCloud all;
            std::size_t blocks = 0;
            auto streamed = StreamPointCloud(path, options, [&](const PointCloud& block, std::uint64_t first) -> Result<void> {
                EXPECT_EQ(first, all.Size());
                EXPECT_EQ(block.rgba.size(), block.Size());
                if (blocks++ == 0) all = block;
                else all.Append(block);
                return {};
            });
            ASSERT_TRUE(streamed) << streamed.error();
            EXPECT_GT(blocks, 1u);
            ExpectSameCloud(all, *read);
        }
        EXPECT_EQ(streamWarnings, wholeWarnings);
        EXPECT_FALSE(wholeWarnings.empty());  // the malformed line (and for PTS the 16-bit colour)
        if (pts) {  // grey before the colour block, and every colour read as 16-bit
            EXPECT_EQ(read->rgba[0], PackRgb(128, 128, 128));
            EXPECT_LE(Red(read->rgba[700001 - 1]), 1);
        }

        // Record ranges: the whole read's rows [first, end), from the first line (before
        // the first mark at row 2^18), from a mark itself, and from the row after a mark
        // (PTS: in the colour block, whose 7 columns the mark keeps).
        auto rows = TextRowCount(path);
        ASSERT_TRUE(rows) << rows.error();
        EXPECT_EQ(*rows, 700001u);
        for (const auto& [first, end] : {std::pair<std::uint64_t, std::uint64_t>{262143, 600000}, {262144, 300000},
                                        {300000, 700001}, {650000, 650001}}) {
            SCOPED_TRACE(first);
            ReadOptions range;
            range.firstRecord = first, range.endRecord = end;
            std::uint64_t next = first;
            auto ranged = StreamPointCloud(path, range, [&](const PointCloud& block, std::uint64_t at) -> Result<void> {
                EXPECT_EQ(at, next);
                EXPECT_EQ(block.origin, read->origin);
                for (std::size_t i = 0; i < block.Size(); ++i)
                    if (block.x[i] != read->x[at + i] || block.rgba[i] != read->rgba[at + i] ||
                        block.attributes.back().As<float>()[i] != read->attributes.back().As<float>()[at + i])
                        return Fail("row " + std::to_string(at + i) + " differs");
                next += block.Size();
                return {};
            });
            ASSERT_TRUE(ranged) << ranged.error();
            EXPECT_EQ(next, end);
        }
    }
}

// A text file the first pass finds unreadable fails before any block is handed on.
TEST(StreamPointCloud, AnUnreadableTextFileFailsBeforeAnyBlock) {
    const fs::path path = test::TestDir() / "garbage.xyz";
    {
        std::ofstream out(path);
        out << "1 2 3\n";
        for (int i = 0; i < 5000; ++i) out << "not a point at all\n";
    }
    bool visited = false;
    auto streamed = StreamPointCloud(path, {}, [&](const PointCloud&, std::uint64_t) -> Result<void> {
        visited = true;
        return {};
    });
    ASSERT_FALSE(streamed);
    EXPECT_FALSE(visited);
    EXPECT_NE(streamed.error().find("garbage.xyz"), std::string::npos) << streamed.error();
}

}  // namespace
}  // namespace lucent::io
