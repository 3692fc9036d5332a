#pragma once
// What a point cloud file says about itself before its points are read: format name,
// version and encoding, and for formats whose header states them, the point count and
// bounds. For `lucent info`; reads only the first bytes (LAS: the header).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "lucent/core/Result.h"

namespace lucent::io {

struct FileDescription {
    std::string format;   // "LAS", "PLY", "PCD", "E57", "SPBR", "PTS", "PTX", "XYZ"
    std::string version;  // "1.2, point format 3", "binary_little_endian 1.0", "0.7 binary_compressed", ...
    std::optional<std::uint64_t> headerPoints;
    std::optional<std::array<Eigen::Vector3d, 2>> headerBounds;  // world min, max
    std::string compression;  // LAZ: "LASzip compressor 2 (pointwise chunked), ..."; else empty
};

Result<FileDescription> DescribeFile(const std::filesystem::path& path);

}  // namespace lucent::io
