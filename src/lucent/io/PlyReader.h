#pragma once
// PLY point clouds: ascii, binary_little_endian and binary_big_endian, read from a memory
// map with one pass per property over blocks of records (no per-line stream parsing).
//
// The vertex element gives the points. x/y/z of any type; if any is not float32 the
// positions are re-expressed as float offsets from a double origin (the first point,
// rounded to whole units), which keeps UTM-size coordinates exact to well below a
// millimetre. red/green/blue (or r/g/b, diffuse_red/...) become 8-bit rgba: uchar as is,
// 16-bit integers scaled by 255/65535, float/double as [0, 1]. nx/ny/nz (or normal_x/...)
// become normals. Every other scalar vertex property is kept as an Attribute in its own
// type. List properties and other elements (faces, range grids) are skipped.
//
// Memory: the cloud's columns (see PointCloud.h); nothing is reserved beyond what the
// file's size can hold, whatever the header claims.
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

// Errors are one line naming the file (and the line for ascii bodies), e.g.
// "scan.ply: header promises 12000000 vertices, file ends after 8400113".
Result<PointCloud> ReadPly(const std::filesystem::path& path, const ReadOptions& options = {});

// The vertex count the header states (0 without a vertex element).
Result<std::uint64_t> ReadPlyVertexCount(const std::filesystem::path& path);

// The points in blocks of about 32 MiB of records, in file order, without holding the
// file (passed pages are released): binary bodies without vertex list properties only.
Result<void> StreamPly(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit);

// The same from bytes in memory (a fuzzer's input, an embedded file); `file` names them
// in messages.
Result<PointCloud> ReadPlyBytes(std::span<const std::byte> bytes, const std::string& file,
                                const ReadOptions& options = {});

}  // namespace lucent::io
