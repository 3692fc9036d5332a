#pragma once
// PCL's PCD format, versions 0.5-0.7: DATA ascii, binary and binary_compressed (LZF,
// column-major inside the block). Fields in any order and of any type:
//   x y z          -> positions (float32 or float64; float64 gets an origin)
//   normal_x/y/z   -> normals
//   rgb / rgba     -> colour, packed 0x00RRGGBB as float32 bits or uint32
//   r g b / red green blue -> colour (16-bit values shifted when any exceeds 255)
//   "_" or COUNT > 1 -> skipped (padding, histograms)
//   anything else  -> an Attribute column in its own type, named in snake_case
//                     ("Intensity" -> "intensity", "GpsTime" -> "gps_time")
// Points with a non-finite coordinate (the gaps of organized clouds) are dropped; the
// count goes to options.warn. VIEWPOINT is not applied (PCL does not apply it either).
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

Result<PointCloud> ReadPcd(const std::filesystem::path& path, const ReadOptions& options);
Result<PointCloud> DecodePcd(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options);

}  // namespace lucent::io
