#pragma once
// Writes LAS: version 1.2 (formats 0-3) normally, 1.4 (formats 6/7) when the cloud's
// coordinate system is WKT only (LAS carries WKT from 1.4 on) or it has over 2^32 - 1
// points. Format: with gps_time -> 1/3/6, with colour -> 2/3/7. Coordinates are
// quantised to 0.1 mm (coarser only when the extent would overflow int32) with the
// cloud's origin as offset. The LAS attribute columns the reader makes (intensity,
// classification, ...) are written back under the same names; normals and "curvature"
// as float32 extra bytes (nx, ny, nz, curvature) with an extra-bytes VLR; others are dropped.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {

class LasFileWriter;

// LAS or LAZ written block by block, for a cloud that passes through memory a block at a
// time (out of core). `layout` gives the columns, origin and coordinate system (the
// first block, say); `count` and `bounds` (in the layout's local frame) are the whole
// cloud's, as the header needs them first. The per-return counts go in at Finish.
// WriteLas and WriteLaz are Create, one Append and Finish: both give the same bytes.
class LasStreamWriter {
public:
    static Result<LasStreamWriter> Create(const PointCloud& layout, std::uint64_t count, const Bounds& bounds,
                                          const std::filesystem::path& path, bool compress,
                                          const WriteOptions& options = {});
    LasStreamWriter(LasStreamWriter&&) noexcept;
    LasStreamWriter& operator=(LasStreamWriter&&) noexcept;
    ~LasStreamWriter();

    // The next points, in the layout's frame (a column the layout lacks is not written).
    Result<void> Append(const PointCloud& block);
    // Fails unless `count` points were appended; else commits the file.
    Result<void> Finish();

private:
    LasStreamWriter() = default;

    std::string name_;
    std::unique_ptr<LasFileWriter> out_;
    WriteOptions options_;
    int format_ = 0;
    bool v14_ = false, rgb_ = false, normals_ = false, curvature_ = false;
    std::size_t recordLength_ = 0;
    std::array<double, 3> scale_{};
    std::array<std::uint64_t, 15> byReturn_{};  // points by return number (1-15)
    std::uint64_t count_ = 0, appended_ = 0;
    std::vector<std::uint8_t> buffer_;
};

// Writes atomically (temporary file beside `path`, then rename).
Result<void> WriteLas(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options);
// The same as LAZ (compressor 2 for formats 0-3; formats 6-8 need compressor 3).
Result<void> WriteLaz(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options);

}  // namespace lucent::io
