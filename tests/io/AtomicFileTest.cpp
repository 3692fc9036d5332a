#include "lucent/io/AtomicFile.h"

#include <gtest/gtest.h>

#include "TestFiles.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {
namespace {

TEST(AtomicFile, CommitReplacesTheTargetAndLeavesNoTemporary) {
    const auto dir = test::TestDir();
    test::WriteBytes(dir / "out.txt", "old");
    auto file = AtomicFile::Create(dir / "out.txt");
    ASSERT_TRUE(file) << file.error();
    ASSERT_TRUE(file->Write("new "));
    std::string big(3 << 20, 'x');  // larger than the buffer
    ASSERT_TRUE(file->Write(big));
    EXPECT_EQ(test::ReadBytes(dir / "out.txt"), "old");  // untouched until Commit
    ASSERT_TRUE(file->Commit());
    EXPECT_EQ(test::ReadBytes(dir / "out.txt"), "new " + big);
    EXPECT_EQ(test::FilesIn(dir), (std::vector<std::string>{"out.txt"}));
}

TEST(AtomicFile, AbandonedWriteLeavesTheTargetAsItWas) {
    const auto dir = test::TestDir();
    test::WriteBytes(dir / "out.txt", "old");
    {
        auto file = AtomicFile::Create(dir / "out.txt");
        ASSERT_TRUE(file);
        ASSERT_TRUE(file->Write(std::string(2 << 20, 'y')));
        EXPECT_EQ(test::FilesIn(dir).size(), 2u);  // the temporary exists meanwhile
    }
    EXPECT_EQ(test::ReadBytes(dir / "out.txt"), "old");
    EXPECT_EQ(test::FilesIn(dir), (std::vector<std::string>{"out.txt"}));
}

TEST(AtomicFile, FailedRenameRemovesTheTemporaryAndNamesTheTarget) {
    const auto dir = test::TestDir();
    std::filesystem::create_directories(dir / "taken.ply" / "inside");  // a non-empty folder cannot be replaced
    PointCloud cloud;
    cloud.x = {1}, cloud.y = {2}, cloud.z = {3};
    auto r = WritePointCloud(cloud, dir / "taken.ply");
    ASSERT_FALSE(r);
    EXPECT_TRUE(r.error().starts_with((dir / "taken.ply").string() + ": cannot replace (")) << r.error();
    EXPECT_EQ(test::FilesIn(dir), (std::vector<std::string>{"taken.ply"}));
    EXPECT_TRUE(std::filesystem::is_directory(dir / "taken.ply" / "inside"));
}

TEST(AtomicFile, MissingFolderIsAClearError) {
    const auto dir = test::TestDir();
    auto file = AtomicFile::Create(dir / "no" / "such" / "out.ply");
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), (dir / "no" / "such" / "out.ply").string() +
                                ": cannot create a temporary file beside it (No such file or directory)");
}

}  // namespace
}  // namespace lucent::io
