#pragma once
// Writes every column of a cloud as PLY: positions (float, or double world coordinates
// origin + offset when the origin is not zero), colour as uchar red/green/blue, normals
// as float nx/ny/nz, each attribute in its own type. binary_little_endian by default,
// ascii when options.binary is false (shortest round-trip decimal text, so reading it
// back gives the same numbers). Written atomically (temporary file + rename).
#include "lucent/io/AtomicFile.h"
#include <filesystem>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {


Result<void> WritePly(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options = {});

// A binary PLY written block by block, for clouds that are never whole in memory (a
// generated billion points, an out-of-core pass's output): the header promises `count`
// points with the columns and origin of `layout` (its points are not written); each
// Append writes a block with the same columns; Commit checks the count and renames the
// temporary file into place. Destroyed uncommitted, it leaves nothing under `path`.
class PlyStreamWriter {
public:
    static Result<PlyStreamWriter> Create(const PointCloud& layout, std::uint64_t count, const std::filesystem::path& path);
    Result<void> Append(const PointCloud& block);
    Result<void> Commit();

private:
    PlyStreamWriter(AtomicFile file, const PointCloud& layout, std::uint64_t count, std::string name);
    AtomicFile file_;
    bool positionsDouble_ = false, colour_ = false, normals_ = false;
    Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
    std::vector<std::pair<std::string, ScalarType>> attributes_;
    std::size_t stride_ = 0;
    std::uint64_t count_ = 0, written_ = 0;
    std::string name_;
    std::vector<std::byte> buffer_;
};

}  // namespace lucent::io
