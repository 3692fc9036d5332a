#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include <gtest/gtest.h>

#include "lucent/io/PlyWriter.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {
namespace {

TEST(GenerateScene, SurvivesAPlyRoundTripWithNormalsAndPartLabels) {
    SceneOptions options;
    options.kind = SceneKind::Building;
    options.points = 5000;
    options.normals = true;
    auto cloud = GenerateScene(options);
    ASSERT_TRUE(cloud) << cloud.error();
    const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "lucent_scene_building.ply";
    ASSERT_TRUE(io::WritePointCloud(*cloud, path));
    auto back = io::ReadPointCloud(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->x, cloud->x);
    EXPECT_EQ(back->z, cloud->z);
    EXPECT_EQ(back->rgba, cloud->rgba);
    EXPECT_EQ(back->nz, cloud->nz);
    const Attribute* part = back->FindAttribute(kPartAttribute);
    ASSERT_NE(part, nullptr);
    ASSERT_EQ(part->Type(), ScalarType::UInt8);
    EXPECT_EQ(part->As<std::uint8_t>(), cloud->FindAttribute(kPartAttribute)->As<std::uint8_t>());
    std::filesystem::remove(path);
}

std::string FileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `lucent generate` streams a PLY block by block: the blocks, written by the stream
// writer, make the very file the whole cloud written at once does (a partial last block
// included: 4.5M points are two full blocks of 2M and a part).
TEST(GenerateScene, StreamedBlocksWriteTheFileOfTheWholeCloud) {
    SceneOptions options;
    options.kind = SceneKind::Building;
    options.points = 4'500'000;
    options.normals = true;
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir());
    auto cloud = GenerateScene(options);
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(io::WritePointCloud(*cloud, dir / "whole.ply"));
    std::optional<io::PlyStreamWriter> writer;
    int blocks = 0;
    auto streamed = GenerateSceneInBlocks(options, [&](const PointCloud& block) -> Result<void> {
        if (!writer) {
            auto created = io::PlyStreamWriter::Create(block, PointCount(options), dir / "streamed.ply");
            if (!created) return Fail(created.error());
            writer.emplace(std::move(*created));
        }
        ++blocks;
        return writer->Append(block);
    });
    ASSERT_TRUE(streamed) << streamed.error();
    ASSERT_TRUE(writer->Commit());
    EXPECT_EQ(blocks, 3);
    EXPECT_TRUE(FileBytes(dir / "whole.ply") == FileBytes(dir / "streamed.ply"));
    std::filesystem::remove(dir / "whole.ply"), std::filesystem::remove(dir / "streamed.ply");
}

TEST(PlyStreamWriter, RefusesAShortOrLongCountAndLeavesNoFile) {
    const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "short.ply";
    std::filesystem::remove(path);
    SceneOptions options;
    options.points = 1000;
    auto cloud = GenerateScene(options);
    ASSERT_TRUE(cloud);
    {
        auto writer = io::PlyStreamWriter::Create(*cloud, 1500, path);
        ASSERT_TRUE(writer);
        ASSERT_TRUE(writer->Append(*cloud));
        auto committed = writer->Commit();
        ASSERT_FALSE(committed);
        EXPECT_NE(committed.error().find("1000 points written, the header promises 1500"), std::string::npos);
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    auto writer = io::PlyStreamWriter::Create(*cloud, 500, path);
    ASSERT_TRUE(writer);
    EXPECT_FALSE(writer->Append(*cloud));
}

}  // namespace
}  // namespace lucent::scene
