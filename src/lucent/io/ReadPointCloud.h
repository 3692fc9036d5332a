#pragma once
// Reading and writing point clouds by file extension. io/ReadPointCloud.cpp holds the
// only list of formats: a new format is one reader file, one table row, one test file.
// Stable API: ReadPointCloud(s), WritePointCloud and their options.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/io/PointFields.h"

namespace lucent::io {

struct ReadOptions {
    std::function<void(std::string_view)> warn;  // non-fatal notes ("... skipped"); may be empty
    ProgressFn progress;                         // may be empty
    // Text readers: a malformed line stops the read (else it is skipped and counted).
    bool strict = false;
    // The columns the caller will use (all by default); readers may give more.
    PointFields fields;
    // StreamPointCloud: only the records [firstRecord, endRecord) of the file (an MPI
    // rank's share), with the origin, CRS and colour depth of the whole file. Binary PLY
    // and LAS skip to them; LAZ decodes only the chunks that hold them.
    std::uint64_t firstRecord = 0, endRecord = ~std::uint64_t(0);
    // StreamPointCloud of LAS/LAZ: the file's colour depth (16-bit: some value above 255),
    // where an earlier pass settled it (LasColourIsSixteenBit); unset, each stream scans
    // the file for it first, which for an 8-bit file is a whole extra read.
    std::optional<bool> sixteenBitColour;
};

struct WriteOptions {
    bool binary = true;  // PLY: binary_little_endian (false: ascii)
    ProgressFn progress;
};

using ReaderFn = Result<PointCloud> (*)(const std::filesystem::path&, const ReadOptions&);

// A block of a file's points, in file order: the points [firstPoint, firstPoint +
// block.Size()) of the file with the columns, origin and CRS the whole read gives. The
// block is only valid during the call.
using BlockVisitor = std::function<Result<void>(const PointCloud& block, std::uint64_t firstPoint)>;
using WriterFn = Result<void> (*)(const PointCloud&, const std::filesystem::path&, const WriteOptions&);

// Picks the reader by extension (case-insensitive). Errors name the file; an unknown
// extension lists the known ones.
Result<PointCloud> ReadPointCloud(const std::filesystem::path& path, const ReadOptions& options = {});

// Reads several files into one cloud (the first file's origin); the scene they form
// renders together.
Result<PointCloud> ReadPointClouds(std::span<const std::filesystem::path> paths, const ReadOptions& options = {});

// Picks the writer by extension. Writes to a temporary file beside `path`, then renames,
// so a failed write never leaves a half file. (Refusing to write over an input is the
// caller's check: only it knows the inputs.)
Result<void> WritePointCloud(const PointCloud& cloud, const std::filesystem::path& path,
                             const WriteOptions& options = {});

// Reads the file in blocks without holding it (out-of-core passes): binary PLY, LAS and
// LAZ. Other formats, and PLY files with ascii bodies or list properties, fail with a
// message saying so. Each call is one pass over the file.
Result<void> StreamPointCloud(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit);
// Whether StreamPointCloud takes this file's format (by extension; a PLY may still fail).
bool CanStreamPointCloud(const std::filesystem::path& path);

// Extensions with a reader / writer, e.g. {".ply", ...}, for help texts.
std::vector<std::string_view> ReadableExtensions();
std::vector<std::string_view> WritableExtensions();

}  // namespace lucent::io
