#pragma once
// ASPRS LAS 1.0-1.4, point formats 0-10, uncompressed or LAZ (decoded in parallel by chunk,
// see laz/LazChunkReader.h).
//
// Positions: X * scale + offset in double, minus the cloud's origin (the header's bounds
// centre, rounded to a metre), stored as float offsets, so UTM coordinates keep their
// millimetres. Colour: 16-bit RGB shifted to 8 bits, unless no value exceeds 255 (writers
// that store 8-bit values in the 16-bit fields). The coordinate system VLRs/EVLRs
// (GeoTIFF keys 34735-34737, WKT 2112) go to cloud.crs. Extra bytes named nx, ny, nz
// (float or double, per the extra-bytes VLR) become the normals, "curvature" an
// attribute; other extra bytes and waveform packets are skipped.
//
// Attribute columns (memory per point): intensity uint16 (2), return_number uint8,
// number_of_returns uint8, classification uint8 (class value without the flag bits),
// user_data uint8, point_source_id uint16, scan_angle float32 degrees (4); gps_time
// float64 (8) for formats 1 and 3-10; nir uint16 for 8 and 10. Format 3 thus takes
// 12 (position) + 4 (rgb) + 12 + 8 = 36 bytes per point.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include "lucent/core/PointCloud.h"
#include "lucent/io/LasFileWriter.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/laz/LazChunkReader.h"

namespace lucent::io {

// What the LAS header says, for `lucent info` and tests; read without the points.
struct LasHeader {
    int versionMajor = 1, versionMinor = 0;
    int pointFormat = 0;
    std::size_t recordLength = 0;
    std::uint64_t pointCount = 0;       // the extended count in LAS 1.4 when set
    std::uint64_t pointDataOffset = 0;
    std::array<double, 3> scale{}, offset{}, min{}, max{};
    std::string systemId, software;
    std::uint16_t globalEncoding = 0;
    std::size_t headerSize = 0;
    std::uint32_t vlrCount = 0;
    std::uint64_t evlrOffset = 0;  // LAS 1.4; 0 when none
    std::uint32_t evlrCount = 0;
    bool compressed = false;  // LAZ: the point format byte's compression bits are set
    std::string laszip;       // LAZ: the LASzip VLR described (laz::Describe); else empty
};

// Reads a LAS file in ~8 MiB blocks (pread), each decoded by all threads (OpenMP).
// Errors name the file.
Result<PointCloud> ReadLas(const std::filesystem::path& path, const ReadOptions& options);

// The same from bytes in memory (tests, fuzzing); `name` prefixes error messages.
Result<PointCloud> DecodeLas(std::span<const std::uint8_t> bytes, const std::string& name,
                             const ReadOptions& options);

Result<LasHeader> ReadLasHeader(const std::filesystem::path& path);

// The points in blocks of a few MiB of records, in file order, without holding the file:
// each block is a cloud of its own with ReadLas's columns, origin and CRS. The colour
// depth is settled for the whole file first (a scan that stops at the first value above
// 255), so blocks carry the colours ReadLas gives.
Result<void> StreamLas(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit);
// Whether any colour value among the records [options.firstRecord, options.endRecord)
// exceeds 255 (the scan stops at the first that does); false for a file without colour.
// The file's depth is the OR over ranges that cover it, e.g. over MPI ranks' shares.
Result<bool> LasColourIsSixteenBit(const std::filesystem::path& path, const ReadOptions& options);

// The point records of a LAS or LAZ file as stored (LAZ decompressed), in file order, in
// blocks of a few MiB: `consume(records, count)` gets `count` records of the header's
// record length. For lossless conversion and for comparing files record by record.
using RecordConsumer = std::function<Result<void>(const std::uint8_t* records, std::size_t count)>;
Result<void> ReadLasRecords(const std::filesystem::path& path, const RecordConsumer& consume, const ReadOptions& options);
// Where a LAZ file's compressed points are and how they are coded (for benchmarks and
// tools that drive laz::DecodeLazPoints themselves). Errors for a LAS file name it.
Result<laz::LazPointData> DecodeLazLayout(std::span<const std::uint8_t> bytes, const std::string& name);

// Everything but the points as stored: the header, the VLRs (without the LASzip VLR)
// and the EVLRs, for writing the same file with or without compression.
Result<LasFileParts> ReadLasParts(const std::filesystem::path& path, const ReadOptions& options);
Result<void> DecodeLasRecords(std::span<const std::uint8_t> bytes, const std::string& name, const RecordConsumer& consume,
                              const ReadOptions& options);
Result<LasHeader> DecodeLasHeader(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace lucent::io
