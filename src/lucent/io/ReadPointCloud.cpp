#include "lucent/io/ReadPointCloud.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "lucent/io/E57Reader.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/PcdReader.h"
#include "lucent/io/PlyReader.h"
#include "lucent/io/PlyWriter.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/io/TextReaders.h"

namespace lucent::io {
namespace {

struct ReaderRow {
    std::string_view extension;  // lower case, with the dot
    ReaderFn read;
};
struct WriterRow {
    std::string_view extension;
    WriterFn write;
};

// The only list of formats. A new format is one row here (plus its reader file).
constexpr ReaderRow kReaders[] = {
    {".ply", ReadPly},   {".las", ReadLas},   {".laz", ReadLas},
    {".pcd", ReadPcd},   {".pts", ReadPts},   {".ptx", ReadPtx},   {".xyz", ReadXyz},
    {".txt", ReadXyz},   {".csv", ReadXyz},   {".spbr", ReadSpbr}, {".e57", ReadE57},
};
constexpr WriterRow kWriters[] = {
    {".ply", WritePly},
    {".las", WriteLas},
    {".laz", WriteLaz},
    {".spbr", WriteSpbr},
};

template <class Rows>
std::string KnownList(const Rows& rows) {
    std::string list;
    for (const auto& row : rows) list += (list.empty() ? "" : ", ") + std::string(row.extension);
    return list;
}

template <class Rows>
Error UnknownExtension(const std::filesystem::path& path, const std::string& ext, const Rows& rows,
                       std::string_view what) {
    if (ext.empty()) return Fail(path.string() + ": no file extension to pick a " + std::string(what) + " by (known: " + KnownList(rows) + ")");
    return Fail(path.string() + ": no point cloud " + std::string(what) + " for '" + ext + "' (known: " + KnownList(rows) + ")");
}

}  // namespace

Result<PointCloud> ReadPointCloud(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string ext = LowerExtension(path);
    for (const ReaderRow& row : kReaders)
        if (row.extension == ext) return row.read(path, options);
    return UnknownExtension(path, ext, kReaders, "reader");
}

Result<PointCloud> ReadPointClouds(std::span<const std::filesystem::path> paths, const ReadOptions& options) {
    if (paths.empty()) return Fail("no input files");
    PointCloud merged;
    for (std::size_t i = 0; i < paths.size(); ++i) {
        auto cloud = ReadPointCloud(paths[i], options);
        if (!cloud) return Fail(cloud.error());
        if (i == 0) merged = std::move(*cloud);
        else merged.Append(*cloud);
    }
    return merged;
}

Result<void> StreamPointCloud(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit) {
    const std::string ext = LowerExtension(path);
    if (ext == ".ply") return StreamPly(path, options, visit);
    if (ext == ".las" || ext == ".laz") return StreamLas(path, options, visit);
    if (ext == ".pts" || ext == ".xyz" || ext == ".txt" || ext == ".csv") return StreamText(path, options, visit);
    return Fail(path.string() + ": read in blocks only from PLY, LAS, LAZ, PTS, XYZ, TXT and CSV files (lucent convert it to .las first)");
}

bool CanStreamPointCloud(const std::filesystem::path& path) {
    const std::string ext = LowerExtension(path);
    return ext == ".ply" || ext == ".las" || ext == ".laz" || ext == ".pts" || ext == ".xyz" || ext == ".txt" ||
           ext == ".csv";
}

Result<void> WritePointCloud(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options) {
    const std::string ext = LowerExtension(path);
    for (const WriterRow& row : kWriters)
        if (row.extension == ext) return row.write(cloud, path, options);
    return UnknownExtension(path, ext, kWriters, "writer");
}

std::vector<std::string_view> ReadableExtensions() {
    std::vector<std::string_view> list;
    for (const ReaderRow& row : kReaders) list.push_back(row.extension);
    return list;
}

std::vector<std::string_view> WritableExtensions() {
    std::vector<std::string_view> list;
    for (const WriterRow& row : kWriters) list.push_back(row.extension);
    return list;
}

}  // namespace lucent::io
