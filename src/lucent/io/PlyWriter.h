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

// The record layout of a binary PLY written block by block: its columns, origin and
// record size, taken from a `layout` cloud (its points are not written).
struct PlyBinaryLayout {
    explicit PlyBinaryLayout(const PointCloud& layout);
    // Whether a block has the layout's columns and origin.
    bool Fits(const PointCloud& block) const;
    bool positionsDouble = false, colour = false, normals = false;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    std::vector<std::pair<std::string, ScalarType>> attributes;
    std::size_t stride = 0;  // bytes a record
};

// A binary PLY written block by block, for clouds that are never whole in memory (a
// generated billion points, an out-of-core pass's output): the header promises `count`
// points with the columns and origin of `layout` (its points are not written); each
// Append writes a block with the same columns; Commit checks the count and renames the
// temporary file into place. Destroyed uncommitted, it leaves nothing under `path`.
//
// Written in parts by several processes (MPI ranks): OpenForParts flushes the header and
// names the temporary file, each process writes its records there with a PlyPartWriter,
// and this writer's owner commits with CommitParts once all are written.
class PlyStreamWriter {
public:
    static Result<PlyStreamWriter> Create(const PointCloud& layout, std::uint64_t count, const std::filesystem::path& path);
    Result<void> Append(const PointCloud& block);
    Result<void> Commit();
    Result<std::filesystem::path> OpenForParts();
    // `written`: the points every part wrote, in all.
    Result<void> CommitParts(std::uint64_t written);

private:
    PlyStreamWriter(AtomicFile file, const PointCloud& layout, std::uint64_t count, std::string name);
    AtomicFile file_;
    PlyBinaryLayout layout_;
    std::uint64_t count_ = 0, written_ = 0;
    std::string name_;
    std::vector<std::byte> buffer_;
};

// One process's part of a PlyStreamWriter's file (its OpenForParts path): blocks written
// at their records' places (pwrite), in any order. `name`: the final file's, for messages.
class PlyPartWriter {
public:
    static Result<PlyPartWriter> Open(const std::filesystem::path& temporary, const PointCloud& layout,
                                      std::uint64_t count, std::string name);
    PlyPartWriter(PlyPartWriter&& other) noexcept;
    PlyPartWriter& operator=(PlyPartWriter&&) = delete;
    PlyPartWriter(const PlyPartWriter&) = delete;
    ~PlyPartWriter();
    // The block's points are records [firstPoint, firstPoint + block.Size()).
    Result<void> WriteAt(std::uint64_t firstPoint, const PointCloud& block);
    std::uint64_t Written() const { return written_; }

private:
    PlyPartWriter(int fd, const PointCloud& layout, std::uint64_t count, std::string name);
    int fd_ = -1;
    PlyBinaryLayout layout_;
    std::uint64_t headerBytes_ = 0, count_ = 0, written_ = 0;
    std::string name_;
    std::vector<std::byte> buffer_;
};

}  // namespace lucent::io
