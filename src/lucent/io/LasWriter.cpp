#include "lucent/io/LasWriter.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <fmt/core.h>

#include "lucent/io/LasExtraBytes.h"
#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasFormat.h"

namespace lucent::io {
namespace {

template <class T>
void Put(std::uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof(T));
}

void PutString(std::uint8_t* p, std::string_view s, std::size_t width) {
    std::memcpy(p, s.data(), std::min(s.size(), width));
}

struct Vlr {
    std::uint16_t recordId;
    std::vector<std::uint8_t> data;
};

std::vector<Vlr> CrsRecords(const CoordinateSystem& crs) {
    std::vector<Vlr> vlrs;
    auto add = [&](std::uint16_t id, const void* data, std::size_t size) {
        const auto* p = static_cast<const std::uint8_t*>(data);
        vlrs.push_back({id, std::vector<std::uint8_t>(p, p + size)});
    };
    if (!crs.geoKeys.empty()) add(34735, crs.geoKeys.data(), crs.geoKeys.size() * 2);
    if (!crs.geoDoubles.empty()) add(34736, crs.geoDoubles.data(), crs.geoDoubles.size() * 8);
    if (!crs.geoAscii.empty()) add(34737, crs.geoAscii.c_str(), crs.geoAscii.size() + 1);
    if (!crs.wkt.empty()) add(2112, crs.wkt.c_str(), crs.wkt.size() + 1);
    return vlrs;
}

// An attribute by name, read as double; null when the cloud lacks it.
struct Source {
    const Attribute* attribute = nullptr;
    double Get(std::size_t i, double fallback = 0) const { return attribute ? attribute->Get(i) : fallback; }
};

}  // namespace

LasStreamWriter::LasStreamWriter(LasStreamWriter&&) noexcept = default;
LasStreamWriter& LasStreamWriter::operator=(LasStreamWriter&&) noexcept = default;
LasStreamWriter::~LasStreamWriter() = default;

Result<LasStreamWriter> LasStreamWriter::Create(const PointCloud& cloud, std::uint64_t n, const Bounds& bounds,
                                                const std::filesystem::path& path, bool compress,
                                                const WriteOptions& options) {
    LasStreamWriter w;
    w.name_ = path.string();
    w.options_ = options;
    w.count_ = n;
    const std::string& name = w.name_;

    // The smallest format that keeps what the cloud has: near infrared needs 1.4's
    // format 8 (which also carries RGB: black where the cloud has no colour). Formats 9
    // and 10 add waveform packets, which no reader here keeps, so they are never needed.
    const bool nir = cloud.FindAttribute("nir") != nullptr;
    const bool wktOnly = !cloud.crs.wkt.empty() && cloud.crs.geoKeys.empty();
    const bool v14 = wktOnly || nir || n > std::numeric_limits<std::uint32_t>::max();
    const bool gps = cloud.FindAttribute("gps_time") != nullptr;
    const bool rgb = cloud.HasColour();
    const int format = nir ? 8 : v14 ? (rgb ? 7 : 6) : (gps ? (rgb ? 3 : 1) : (rgb ? 2 : 0));
    const LasLayout layout = LasLayout::For(format);
    const std::size_t headerSize = v14 ? 375 : 227;
    // Normals (and curvature) go in float32 extra bytes, described by an extra-bytes VLR.
    std::vector<std::string> extraNames;
    w.normals_ = cloud.HasNormals(), w.curvature_ = cloud.FindAttribute("curvature") != nullptr;
    if (w.normals_) extraNames = {"nx", "ny", "nz"};
    if (w.curvature_) extraNames.push_back("curvature");
    const std::size_t recordLength = layout.size + 4 * extraNames.size();
    w.format_ = format, w.v14_ = v14, w.rgb_ = rgb, w.recordLength_ = recordLength;

    // 0.1 mm steps around the origin, coarser by tens while the extent overflows int32.
    std::array<double, 3> offset{};
    for (int a = 0; a < 3; ++a) {
        offset[a] = cloud.origin[a];
        const double reach = bounds.Empty() ? 0.0 : std::max(std::abs(double(bounds.min[a])), std::abs(double(bounds.max[a])));
        w.scale_[a] = 1e-4;
        while (reach / w.scale_[a] > 2.0e9) w.scale_[a] *= 10;
    }

    const std::vector<Vlr> vlrs = CrsRecords(cloud.crs);
    for (const auto& v : vlrs)
        if (v.data.size() > 65535) return Fail(name + ": coordinate system record of " + std::to_string(v.data.size()) + " bytes does not fit a LAS VLR");

    std::vector<std::uint8_t> header(headerSize, 0);
    std::uint8_t* h = header.data();
    std::memcpy(h, "LASF", 4);
    if (v14 && !cloud.crs.wkt.empty()) Put<std::uint16_t>(h + 6, 1u << 4);  // WKT bit
    h[24] = 1, h[25] = v14 ? 4 : 2;
    PutString(h + 26, "lucent", 32);
    PutString(h + 58, "lucent", 32);
    Put<std::uint16_t>(h + 94, std::uint16_t(headerSize));
    h[104] = std::uint8_t(format);
    Put<std::uint16_t>(h + 105, std::uint16_t(recordLength));
    if (n <= std::numeric_limits<std::uint32_t>::max() && format < 6) Put<std::uint32_t>(h + 107, std::uint32_t(n));
    for (int a = 0; a < 3; ++a) {
        Put<double>(h + 131 + 8 * a, w.scale_[a]);
        Put<double>(h + 155 + 8 * a, offset[a]);
        Put<double>(h + 179 + 16 * a, bounds.Empty() ? 0.0 : offset[a] + double(bounds.max[a]));
        Put<double>(h + 187 + 16 * a, bounds.Empty() ? 0.0 : offset[a] + double(bounds.min[a]));
    }
    if (v14) Put<std::uint64_t>(h + 247, n);
    LasFileParts parts;
    for (const auto& v : vlrs) parts.vlrs.push_back(MakeVlr("LASF_Projection", v.recordId, "", v.data));
    if (!extraNames.empty())
        parts.vlrs.push_back(MakeVlr("LASF_Spec", kExtraBytesRecordId, "normals", FloatExtraBytes(extraNames)));

    parts.header = std::move(header);
    auto out = LasFileWriter::Create(path, std::move(parts), compress, options);
    if (!out) return Fail(out.error());
    w.out_ = std::make_unique<LasFileWriter>(std::move(*out));
    return w;
}

Result<void> LasStreamWriter::Append(const PointCloud& cloud) {
    const std::size_t n = cloud.Size();
    if (appended_ + n > count_)
        return Fail(fmt::format("{}: {} points written where the header says {}", name_, appended_ + n, count_));
    const LasLayout layout = LasLayout::For(format_);
    const std::size_t recordLength = recordLength_;
    const auto& scale = scale_;
    const Source intensity{cloud.FindAttribute("intensity")}, returnNumber{cloud.FindAttribute("return_number")},
        numberOfReturns{cloud.FindAttribute("number_of_returns")}, classification{cloud.FindAttribute("classification")},
        userData{cloud.FindAttribute("user_data")}, pointSourceId{cloud.FindAttribute("point_source_id")},
        scanAngle{cloud.FindAttribute("scan_angle")}, gpsTime{cloud.FindAttribute("gps_time")},
        nearInfrared{cloud.FindAttribute("nir")}, curvature{curvature_ ? cloud.FindAttribute("curvature") : nullptr};
    const bool rgb = rgb_ && cloud.HasColour(), normals = normals_ && cloud.HasNormals();

    constexpr std::size_t kChunk = 1 << 16;
    buffer_.resize(kChunk * recordLength);
    for (std::size_t begin = 0; begin < n; begin += kChunk) {
        const std::size_t end = std::min(n, begin + kChunk);
        std::fill(buffer_.begin(), buffer_.end(), 0);
        for (std::size_t i = begin; i < end; ++i) {
            std::uint8_t* r = buffer_.data() + (i - begin) * recordLength;
            const float local[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
            for (int a = 0; a < 3; ++a)
                Put<std::int32_t>(r + 4 * a, std::int32_t(std::llround(double(local[a]) / scale[a])));
            Put<std::uint16_t>(r + 12, std::uint16_t(std::clamp(intensity.Get(i), 0.0, 65535.0)));
            const int ret = int(std::clamp(returnNumber.Get(i, 1), 0.0, 15.0));
            const int rets = int(std::clamp(numberOfReturns.Get(i, 1), 0.0, 15.0));
            const int cls = int(std::clamp(classification.Get(i), 0.0, 255.0));
            if (ret >= 1) ++byReturn_[std::size_t(std::min(ret, layout.extended ? 15 : 5) - 1)];
            if (layout.extended) {
                r[14] = std::uint8_t(ret | (rets << 4));
                r[16] = std::uint8_t(cls);
                r[17] = std::uint8_t(std::clamp(userData.Get(i), 0.0, 255.0));
                Put<std::int16_t>(r + 18, std::int16_t(std::clamp(std::round(scanAngle.Get(i) / 0.006), -30000.0, 30000.0)));
                Put<std::uint16_t>(r + 20, std::uint16_t(std::clamp(pointSourceId.Get(i), 0.0, 65535.0)));
            } else {
                r[14] = std::uint8_t(std::min(ret, 7) | (std::min(rets, 7) << 3));
                r[15] = std::uint8_t(std::min(cls, 31));
                r[16] = std::uint8_t(std::int8_t(std::clamp(std::round(scanAngle.Get(i)), -90.0, 90.0)));
                r[17] = std::uint8_t(std::clamp(userData.Get(i), 0.0, 255.0));
                Put<std::uint16_t>(r + 18, std::uint16_t(std::clamp(pointSourceId.Get(i), 0.0, 65535.0)));
            }
            if (layout.gpsTime >= 0) Put<double>(r + layout.gpsTime, gpsTime.Get(i));
            if (layout.nir >= 0) Put<std::uint16_t>(r + layout.nir, std::uint16_t(std::clamp(nearInfrared.Get(i), 0.0, 65535.0)));
            if (layout.rgb >= 0 && rgb) {
                // 8 -> 16 bits by repeating the byte, so 255 becomes 65535.
                const std::uint32_t c = cloud.rgba[i];
                Put<std::uint16_t>(r + layout.rgb, std::uint16_t(Red(c) * 257));
                Put<std::uint16_t>(r + layout.rgb + 2, std::uint16_t(Green(c) * 257));
                Put<std::uint16_t>(r + layout.rgb + 4, std::uint16_t(Blue(c) * 257));
            }
            if (normals) {
                Put<float>(r + layout.size, cloud.nx[i]);
                Put<float>(r + layout.size + 4, cloud.ny[i]);
                Put<float>(r + layout.size + 8, cloud.nz[i]);
            }
            if (curvature_) Put<float>(r + recordLength - 4, float(curvature.Get(i)));
        }
        LUCENT_TRY(out_->Append(buffer_.data(), end - begin));
        ReportProgress(options_.progress, "writing " + name_, double(appended_ + end) / double(count_));
    }
    appended_ += n;
    return {};
}

Result<void> LasStreamWriter::Finish() {
    if (appended_ != count_)
        return Fail(fmt::format("{}: {} points written where the header says {}", name_, appended_, count_));
    // Per-return counts: legacy 5 slots of 32 bits at 111, 1.4 also 15 of 64 bits at 255.
    std::vector<std::uint8_t> field;
    if (v14_) {
        field.resize(15 * 8);
        for (std::size_t k = 0; k < 15; ++k) Put<std::uint64_t>(field.data() + 8 * k, byReturn_[k]);
        LUCENT_TRY(out_->RewriteHeader(255, field));
    } else {
        field.resize(5 * 4);
        for (std::size_t k = 0; k < 5; ++k)
            Put<std::uint32_t>(field.data() + 4 * k, std::uint32_t(std::min<std::uint64_t>(byReturn_[k], 0xFFFFFFFFu)));
        LUCENT_TRY(out_->RewriteHeader(111, field));
    }
    return out_->Finish();
}

namespace {

Result<void> WriteLasOrLaz(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options,
                           bool compress) {
    LUCENT_TRY(cloud.Validate());
    auto writer = LasStreamWriter::Create(cloud, cloud.Size(), ComputeBounds(cloud), path, compress, options);
    if (!writer) return Fail(writer.error());
    LUCENT_TRY(writer->Append(cloud));
    return writer->Finish();
}

}  // namespace

Result<void> WriteLas(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options) {
    return WriteLasOrLaz(cloud, path, options, false);
}

Result<void> WriteLaz(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options) {
    return WriteLasOrLaz(cloud, path, options, true);
}

}  // namespace lucent::io
