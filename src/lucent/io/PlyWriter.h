#pragma once
// Writes every column of a cloud as PLY: positions (float, or double world coordinates
// origin + offset when the origin is not zero), colour as uchar red/green/blue, normals
// as float nx/ny/nz, each attribute in its own type. binary_little_endian by default,
// ascii when options.binary is false (shortest round-trip decimal text, so reading it
// back gives the same numbers). Written atomically (temporary file + rename).
#include <filesystem>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

Result<void> WritePly(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options = {});

}  // namespace lucent::io
