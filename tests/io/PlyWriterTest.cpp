#include "lucent/io/PlyWriter.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "TestFiles.h"
#include "lucent/core/Random.h"
#include "lucent/io/PlyReader.h"

namespace lucent::io {
namespace {

// A cloud with every column: colour, normals and one attribute of each type holding
// that type's extremes, plus seeded random positions.
PointCloud EveryColumn(std::size_t n, Eigen::Vector3d origin = Eigen::Vector3d::Zero()) {
    Rng rng(42);
    const auto position = [&] { return rng.Uniform(-1000.f, 1000.f); };
    const auto unit = [&] { return rng.Uniform(-1.f, 1.f); };
    PointCloud c;
    c.origin = origin;
    for (std::size_t i = 0; i < n; ++i) {
        c.x.push_back(position()), c.y.push_back(position()), c.z.push_back(position() * 1e-3f);
        const std::uint64_t bits = rng.NextU64();
        c.rgba.push_back(PackRgb(std::uint8_t(bits), std::uint8_t(bits >> 8), std::uint8_t(bits >> 16)));
        c.nx.push_back(unit()), c.ny.push_back(unit()), c.nz.push_back(unit());
    }
    for (ScalarType type : test::kTypes) {
        Attribute a("value_" + std::string(Name(type)), type, n);
        std::visit(
            [&](auto& values) {
                using T = typename std::decay_t<decltype(values)>::value_type;
                for (std::size_t i = 0; i < n; ++i) {
                    switch (i % 4) {
                        case 0: values[i] = std::numeric_limits<T>::lowest(); break;
                        case 1: values[i] = std::numeric_limits<T>::max(); break;
                        case 2: values[i] = std::is_floating_point_v<T> ? T(rng.Uniform(-1.0, 1.0)) : T(rng.NextU64()); break;
                        default: values[i] = std::is_floating_point_v<T> ? std::numeric_limits<T>::denorm_min() : T(1);
                    }
                }
            },
            a.values);
        c.attributes.push_back(std::move(a));
    }
    return c;
}

void ExpectSameColumns(const PointCloud& a, const PointCloud& b) {
    ASSERT_EQ(a.Size(), b.Size());
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(a.nx, b.nx);
    EXPECT_EQ(a.ny, b.ny);
    EXPECT_EQ(a.nz, b.nz);
    ASSERT_EQ(a.attributes.size(), b.attributes.size());
    for (std::size_t k = 0; k < a.attributes.size(); ++k) {
        EXPECT_EQ(a.attributes[k].name, b.attributes[k].name);
        EXPECT_EQ(a.attributes[k].values, b.attributes[k].values) << a.attributes[k].name;
    }
}

TEST(PlyWriter, RoundTripsEveryColumnExactlyInBinaryAndAscii) {
    const auto dir = test::TestDir();
    const PointCloud cloud = EveryColumn(1000);
    for (bool binary : {true, false}) {
        SCOPED_TRACE(binary ? "binary" : "ascii");
        WriteOptions options;
        options.binary = binary;
        ASSERT_TRUE(WritePly(cloud, dir / "all.ply", options));
        auto back = ReadPly(dir / "all.ply");
        ASSERT_TRUE(back) << back.error();
        EXPECT_TRUE(back->origin.isZero());
        ExpectSameColumns(cloud, *back);
    }
}

TEST(PlyWriter, RoundTripsTheCommonLayoutsExactly) {
    // xyz, xyz+rgb, xyz+normals, xyz+rgb+normals: the reader's one-pass fast path.
    const auto dir = test::TestDir();
    for (bool colour : {false, true}) {
        for (bool normals : {false, true}) {
            SCOPED_TRACE(std::string(colour ? "colour " : "") + (normals ? "normals" : ""));
            PointCloud cloud = EveryColumn(70000);  // more than one block of records
            cloud.attributes.clear();
            if (!colour) cloud.rgba.clear();
            if (!normals) cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
            for (bool binary : {true, false}) {
                WriteOptions options;
                options.binary = binary;
                ASSERT_TRUE(WritePly(cloud, dir / "c.ply", options));
                auto back = ReadPly(dir / "c.ply");
                ASSERT_TRUE(back) << back.error();
                ExpectSameColumns(cloud, *back);
            }
        }
    }
}

TEST(PlyWriter, WritesTheHeaderItDocuments) {
    const auto dir = test::TestDir();
    PointCloud cloud;
    cloud.x = {1}, cloud.y = {2}, cloud.z = {3};
    cloud.rgba = {PackRgb(1, 2, 3)};
    cloud.attributes.emplace_back("intensity", ScalarType::UInt16, 1);
    WriteOptions ascii;
    ascii.binary = false;
    ASSERT_TRUE(WritePly(cloud, dir / "h.ply", ascii));
    EXPECT_EQ(test::ReadBytes(dir / "h.ply"),
              "ply\nformat ascii 1.0\ncomment written by lucent\nelement vertex 1\nproperty float x\n"
              "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
              "property ushort intensity\nend_header\n1 2 3 1 2 3 0\n");
}

TEST(PlyWriter, UtmOriginIsWrittenAsDoubleAndKeepsMillimetres) {
    const auto dir = test::TestDir();
    const Eigen::Vector3d origin(512345.0, 5412345.0, 300.0);
    const PointCloud cloud = EveryColumn(500, origin);
    for (bool binary : {true, false}) {
        SCOPED_TRACE(binary ? "binary" : "ascii");
        WriteOptions options;
        options.binary = binary;
        ASSERT_TRUE(WritePly(cloud, dir / "utm.ply", options));
        EXPECT_NE(test::ReadBytes(dir / "utm.ply").find("property double x\n"), std::string::npos);
        auto back = ReadPly(dir / "utm.ply");
        ASSERT_TRUE(back) << back.error();
        EXPECT_FALSE(back->origin.isZero());
        for (std::size_t i = 0; i < cloud.Size(); ++i)
            for (int a = 0; a < 3; ++a) ASSERT_NEAR(back->World(i)[a], cloud.World(i)[a], 1e-4) << i;
        EXPECT_EQ(back->rgba, cloud.rgba);
        EXPECT_EQ(back->attributes[3].values, cloud.attributes[3].values);
    }
}

TEST(PlyWriter, RefusesAttributesItCouldNotReadBack) {
    const auto dir = test::TestDir();
    const std::string file = (dir / "a.ply").string();
    PointCloud cloud;
    cloud.x = {1}, cloud.y = {2}, cloud.z = {3};
    cloud.attributes.emplace_back("x", ScalarType::UInt8, 1);
    auto r = WritePly(cloud, dir / "a.ply");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), file + ": attribute 'x' has the name of a position, colour or normal column");
    cloud.attributes[0].name = "two words";
    r = WritePly(cloud, dir / "a.ply");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), file + ": attribute name 'two words' is not a ply property name (space or control character)");
    cloud.attributes[0].name = "r";
    cloud.attributes.emplace_back("diffuse_green", ScalarType::UInt8, 1);
    cloud.attributes.emplace_back("b", ScalarType::UInt8, 1);
    r = WritePly(cloud, dir / "a.ply");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), file + ": attributes would be read back as colour (one per channel of red/green/blue or an alias)");
    EXPECT_TRUE(test::FilesIn(dir).empty());
}

TEST(PlyWriter, WritesAttributesNamedLikeAnIncompleteColour) {
    // A lone "r" (say, a radius) is an attribute both ways; so is "red" beside a real colour.
    const auto dir = test::TestDir();
    PointCloud cloud;
    cloud.x = {1}, cloud.y = {2}, cloud.z = {3};
    cloud.attributes.emplace_back("r", ScalarType::Float32, 1);
    cloud.attributes[0].Set(0, 0.25);
    ASSERT_TRUE(WritePly(cloud, dir / "r.ply"));
    auto back = ReadPly(dir / "r.ply");
    ASSERT_TRUE(back) << back.error();
    EXPECT_FALSE(back->HasColour());
    ASSERT_NE(back->FindAttribute("r"), nullptr);
    EXPECT_EQ(back->FindAttribute("r")->Get(0), 0.25);

    cloud.rgba = {PackRgb(1, 2, 3)};
    cloud.attributes.emplace_back("g", ScalarType::UInt8, 1);
    cloud.attributes.emplace_back("b", ScalarType::UInt8, 1);
    ASSERT_TRUE(WritePly(cloud, dir / "rgb.ply"));
    back = ReadPly(dir / "rgb.ply");
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->rgba, cloud.rgba);
    EXPECT_EQ(back->attributes.size(), 3u);
}

TEST(PlyWriter, RefusesAnInconsistentCloud) {
    const auto dir = test::TestDir();
    PointCloud cloud;
    cloud.x = {1, 2}, cloud.y = {2, 3}, cloud.z = {3, 4};
    cloud.rgba = {PackRgb(1, 2, 3)};
    auto r = WritePly(cloud, dir / "bad.ply");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "bad.ply").string() + ": cannot write: colour column has 1 values for 2 points");
}

TEST(PlyWriter, RoundTripsAnEmptyCloud) {
    const auto dir = test::TestDir();
    ASSERT_TRUE(WritePly(PointCloud{}, dir / "empty.ply"));
    auto back = ReadPly(dir / "empty.ply");
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->Size(), 0u);
}

// As MPI ranks write one file: the header by the stream writer, each part by a writer of
// its own at its records' offset, in any order; the bytes WritePly gives the whole.
TEST(PlyPartWriter, PartsWrittenInAnyOrderGiveTheWholeFile) {
    const auto dir = test::TestDir();
    const Eigen::Vector3d origin(500000.0, 4000000.0, 12.5);  // double positions
    const std::vector<PointCloud> parts = {EveryColumn(1000, origin), EveryColumn(1, origin), EveryColumn(2500, origin)};
    PointCloud whole = parts[0];
    whole.Append(parts[1]), whole.Append(parts[2]);
    ASSERT_TRUE(WritePly(whole, dir / "whole.ply"));

    auto writer = PlyStreamWriter::Create(parts[0], whole.Size(), dir / "parts.ply");
    ASSERT_TRUE(writer) << writer.error();
    auto temporary = writer->OpenForParts();
    ASSERT_TRUE(temporary) << temporary.error();
    std::uint64_t written = 0;
    for (const std::size_t k : {2u, 0u, 1u}) {
        auto part = PlyPartWriter::Open(*temporary, parts[0], whole.Size(), "parts.ply");
        ASSERT_TRUE(part) << part.error();
        const std::uint64_t first = k == 0 ? 0 : k == 1 ? 1000 : 1001;
        ASSERT_TRUE(part->WriteAt(first, parts[k]));
        written += part->Written();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "parts.ply"));  // not before the commit
    ASSERT_TRUE(writer->CommitParts(written));
    EXPECT_EQ(test::ReadBytes(dir / "parts.ply"), test::ReadBytes(dir / "whole.ply"));
}

TEST(PlyPartWriter, RefusesRecordsPastTheCountAndAShortCommitLeavesNoFile) {
    const auto dir = test::TestDir();
    const PointCloud cloud = EveryColumn(100);
    auto writer = PlyStreamWriter::Create(cloud, 150, dir / "short.ply");
    ASSERT_TRUE(writer) << writer.error();
    auto temporary = writer->OpenForParts();
    ASSERT_TRUE(temporary) << temporary.error();
    auto part = PlyPartWriter::Open(*temporary, cloud, 150, "short.ply");
    ASSERT_TRUE(part) << part.error();
    EXPECT_FALSE(part->WriteAt(51, cloud));  // records 51..150 of 150
    ASSERT_TRUE(part->WriteAt(0, cloud));
    const auto committed = writer->CommitParts(part->Written());
    ASSERT_FALSE(committed);
    EXPECT_NE(committed.error().find("100 points written, the header promises 150"), std::string::npos) << committed.error();
    writer = Fail("destroyed uncommitted");  // as a failed job's writer goes
    EXPECT_TRUE(test::FilesIn(dir).empty());
    EXPECT_FALSE(PlyPartWriter::Open(*temporary, cloud, 150, "short.ply"));  // its file is gone
}

}  // namespace
}  // namespace lucent::io
