#pragma once
// ASTM E2807 (E57), the exchange format of terrestrial laser scanners, read from the
// standard: the 48-byte header, 1024-byte pages each ending in a CRC-32C (all checked
// before anything is decoded), the XML section (pugixml) and the binary
// CompressedVector sections of each data3D scan.
//
// Per scan: cartesianX/Y/Z or sphericalRange/Azimuth/Elevation, as Float (single or
// double), Integer or ScaledInteger (bit-packed, LSB first); colorRed/Green/Blue scaled
// to 8 bits by their colorLimits (else the prototype's range); intensity kept raw as a
// float32 "intensity" column. Points whose cartesian/sphericalInvalidState is 2 are
// dropped and counted. Each scan's pose (unit quaternion + translation) is applied in
// double precision. Other fields are decoded and discarded.
//
// Scans with different fields merge with a stated fill: points of a scan without colour
// get mid grey (128, 128, 128), without intensity get 0 (PointCloud::Append).
//
// Memory: the cloud's columns plus 3 bytes per point of the largest scan while its
// colour is decoded; each data packet (at most 64 KiB) is copied once.
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

Result<PointCloud> ReadE57(const std::filesystem::path& path, const ReadOptions& options);
Result<PointCloud> DecodeE57(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options);

// CRC-32C (Castagnoli) as E57 pages carry it: uses the CPU's CRC32 instruction when it
// has one, else Boost.CRC. Exposed for the tests that build E57 files.
std::uint32_t Crc32c(std::span<const std::uint8_t> bytes);

}  // namespace lucent::io
