#include "lucent/io/FileDescription.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "lucent/io/ByteReader.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/TextScanner.h"

namespace lucent::io {
namespace {

// The value after `key` on the first header line that starts with it ("" if none).
std::string HeaderValue(std::span<const std::uint8_t> bytes, std::string_view key, std::size_t maxLines) {
    TextScanner text(bytes.subspan(0, std::min<std::size_t>(bytes.size(), 1 << 16)));
    std::string_view line;
    for (std::size_t i = 0; i < maxLines && text.NextLine(line); ++i) {
        line = Trim(line);
        if (line.starts_with(key)) return std::string(Trim(line.substr(key.size())));
    }
    return "";
}

}  // namespace

Result<FileDescription> DescribeFile(const std::filesystem::path& path) {
    const std::string ext = LowerExtension(path);
    FileDescription d;
    if (ext == ".las" || ext == ".laz") {
        auto h = ReadLasHeader(path);
        if (!h) return Fail(h.error());
        d.format = h->compressed ? "LAZ" : "LAS";
        if (h->compressed) d.compression = "LASzip " + h->laszip;
        d.version = std::to_string(h->versionMajor) + "." + std::to_string(h->versionMinor) + ", point format " + std::to_string(h->pointFormat);
        d.headerPoints = h->pointCount;
        d.headerBounds = std::array<Eigen::Vector3d, 2>{Eigen::Vector3d(h->min[0], h->min[1], h->min[2]),
                                                         Eigen::Vector3d(h->max[0], h->max[1], h->max[2])};
        return d;
    }
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    const std::span<const std::uint8_t> bytes = AsUnsigned(file->Bytes());
    if (ext == ".ply") {
        d.format = "PLY";
        d.version = HeaderValue(bytes, "format ", 4);
        if (const std::string n = HeaderValue(bytes, "element vertex ", 200); !n.empty()) {
            std::uint64_t v;
            if (ParseNumber(n, v)) d.headerPoints = v;
        }
    } else if (ext == ".pcd") {
        d.format = "PCD";
        d.version = HeaderValue(bytes, "VERSION ", 1000) + " " + HeaderValue(bytes, "DATA ", 1000);
        std::uint64_t v;
        if (ParseNumber(HeaderValue(bytes, "POINTS ", 1000), v)) d.headerPoints = v;
    } else if (ext == ".e57") {
        d.format = "E57";
        if (bytes.size() >= 16 && std::memcmp(bytes.data(), "ASTM-E57", 8) == 0)
            d.version = std::to_string(Load<std::uint32_t>(bytes.data() + 8)) + "." + std::to_string(Load<std::uint32_t>(bytes.data() + 12));
    } else if (ext == ".spbr") {
        d.format = "SPBR";
        const std::string first = HeaderValue(bytes, "#/SPBR_", 1);
        d.version = first == "Binary_Data" ? "binary" : first == "ASCII_Data" ? "ascii" : "";
        std::uint64_t v;
        if (ParseNumber(HeaderValue(bytes, "#/NumParticles", 200), v)) d.headerPoints = v;
    } else if (ext == ".pts" || ext == ".ptx") {
        d.format = ext == ".pts" ? "PTS" : "PTX";
        d.version = "text";
    } else {
        d.format = "XYZ";
        d.version = "text";
    }
    return d;
}

}  // namespace lucent::io
