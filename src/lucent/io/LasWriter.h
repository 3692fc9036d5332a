#pragma once
// Writes LAS: version 1.2 (formats 0-3) normally, 1.4 (formats 6/7) when the cloud's
// coordinate system is WKT only (LAS carries WKT from 1.4 on) or it has over 2^32 - 1
// points. Format: with gps_time -> 1/3/6, with colour -> 2/3/7. Coordinates are
// quantised to 0.1 mm (coarser only when the extent would overflow int32) with the
// cloud's origin as offset. The LAS attribute columns the reader makes (intensity,
// classification, ...) are written back under the same names; normals and "curvature"
// as float32 extra bytes (nx, ny, nz, curvature) with an extra-bytes VLR; others are dropped.
#include <filesystem>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

// Writes atomically (temporary file beside `path`, then rename).
Result<void> WriteLas(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options);
// The same as LAZ (compressor 2 for formats 0-3; formats 6-8 need compressor 3).
Result<void> WriteLaz(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options);

}  // namespace lucent::io
