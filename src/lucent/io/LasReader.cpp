#include "lucent/io/LasReader.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "lucent/io/ByteReader.h"
#include "lucent/io/LasFormat.h"
#include "lucent/io/MappedFile.h"

namespace lucent::io {
namespace {

constexpr std::size_t kMinHeaderSize = 227;  // LAS 1.0-1.2
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::size_t kEvlrHeaderSize = 60;

std::string Num(std::uint64_t v) { return std::to_string(v); }

// The point columns decoded in one pass over the records. Pointers are null for
// columns the format lacks, so the loop below is instantiated per format family.
struct Columns {
    float *x, *y, *z;
    std::uint16_t* intensity;
    std::uint8_t *returnNumber, *numberOfReturns, *classification, *userData;
    std::uint16_t* pointSourceId;
    float* scanAngle;
    double* gpsTime;
    std::uint32_t* rgba;
    std::uint16_t* nir;
};

struct Transform {
    std::array<double, 3> scale, shift;  // local = X * scale + shift, shift = offset - origin
};

template <bool kExtended, bool kGps, bool kRgb, bool kNir>
void DecodeRange(const std::uint8_t* records, std::size_t stride, const LasLayout& layout,
                 const Transform& t, int rgbShift, const Columns& c, std::size_t begin,
                 std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
        const std::uint8_t* r = records + i * stride;
        c.x[i] = float(double(Load<std::int32_t>(r + 0)) * t.scale[0] + t.shift[0]);
        c.y[i] = float(double(Load<std::int32_t>(r + 4)) * t.scale[1] + t.shift[1]);
        c.z[i] = float(double(Load<std::int32_t>(r + 8)) * t.scale[2] + t.shift[2]);
        c.intensity[i] = Load<std::uint16_t>(r + 12);
        const std::uint8_t returns = r[14];
        if constexpr (kExtended) {
            c.returnNumber[i] = returns & 0x0F;
            c.numberOfReturns[i] = returns >> 4;
            c.classification[i] = r[16];
            c.userData[i] = r[17];
            c.scanAngle[i] = float(Load<std::int16_t>(r + 18)) * 0.006f;
            c.pointSourceId[i] = Load<std::uint16_t>(r + 20);
        } else {
            c.returnNumber[i] = returns & 0x07;
            c.numberOfReturns[i] = (returns >> 3) & 0x07;
            c.classification[i] = r[15] & 0x1F;
            c.scanAngle[i] = float(std::int8_t(r[16]));
            c.userData[i] = r[17];
            c.pointSourceId[i] = Load<std::uint16_t>(r + 18);
        }
        if constexpr (kGps) c.gpsTime[i] = Load<double>(r + layout.gpsTime);
        if constexpr (kRgb) {
            const std::uint8_t* p = r + layout.rgb;
            c.rgba[i] = PackRgb(std::uint8_t(Load<std::uint16_t>(p) >> rgbShift),
                                std::uint8_t(Load<std::uint16_t>(p + 2) >> rgbShift),
                                std::uint8_t(Load<std::uint16_t>(p + 4) >> rgbShift));
        }
        if constexpr (kNir) c.nir[i] = Load<std::uint16_t>(r + layout.nir);
    }
}

using DecodeFn = void (*)(const std::uint8_t*, std::size_t, const LasLayout&, const Transform&, int,
                          const Columns&, std::size_t, std::size_t);

template <bool kExtended, bool kGps, bool kRgb>
DecodeFn PickNir(bool nir) {
    return nir ? DecodeRange<kExtended, kGps, kRgb, true> : DecodeRange<kExtended, kGps, kRgb, false>;
}
template <bool kExtended, bool kGps>
DecodeFn PickRgb(bool rgb, bool nir) {
    return rgb ? PickNir<kExtended, kGps, true>(nir) : PickNir<kExtended, kGps, false>(nir);
}
template <bool kExtended>
DecodeFn PickGps(bool gps, bool rgb, bool nir) {
    return gps ? PickRgb<kExtended, true>(rgb, nir) : PickRgb<kExtended, false>(rgb, nir);
}
DecodeFn PickDecoder(const LasLayout& l) {
    const bool gps = l.gpsTime >= 0, rgb = l.rgb >= 0, nir = l.nir >= 0;
    return l.extended ? PickGps<true>(gps, rgb, nir) : PickGps<false>(gps, rgb, nir);
}

// True when some colour value exceeds 255, i.e. the file uses the full 16-bit range as
// the standard says. Stops at the first such value, so it costs little on normal files.
bool UsesSixteenBitColour(const std::uint8_t* records, std::size_t stride, std::size_t count, int rgbOffset) {
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* p = records + i * stride + rgbOffset;
        if ((Load<std::uint16_t>(p) | Load<std::uint16_t>(p + 2) | Load<std::uint16_t>(p + 4)) > 255) return true;
    }
    return false;
}

// Coordinate system records: GeoTIFF keys and WKT (LASF_Projection), the rest ignored.
void KeepCrsRecord(std::string_view userId, std::uint16_t recordId, const std::uint8_t* data, std::size_t size,
                   CoordinateSystem& crs) {
    if (userId != "LASF_Projection") return;
    switch (recordId) {
        case 34735:
            crs.geoKeys.resize(size / 2);
            std::memcpy(crs.geoKeys.data(), data, crs.geoKeys.size() * 2);
            break;
        case 34736:
            crs.geoDoubles.resize(size / 8);
            std::memcpy(crs.geoDoubles.data(), data, crs.geoDoubles.size() * 8);
            break;
        case 34737: crs.geoAscii = std::string(FixedString(data, size)); break;
        case 2112: crs.wkt = std::string(FixedString(data, size)); break;
        default: break;
    }
}

std::string LazHint(const std::string& name) {
    return name + ": LAZ (compressed LAS) is not supported; decompress it first, e.g. `laszip -i " + name +
           " -o out.las` or `pdal translate " + name + " out.las`";
}

}  // namespace

Result<LasHeader> DecodeLasHeader(std::span<const std::uint8_t> bytes, const std::string& name) {
    if (bytes.size() < 4 || std::memcmp(bytes.data(), "LASF", 4) != 0)
        return Fail(name + ": not a LAS file (no LASF signature)");
    if (bytes.size() < kMinHeaderSize)
        return Fail(name + ": file is " + Num(bytes.size()) + " bytes, too short for a LAS header (227)");
    const std::uint8_t* h = bytes.data();
    LasHeader header;
    header.globalEncoding = Load<std::uint16_t>(h + 6);
    header.versionMajor = h[24];
    header.versionMinor = h[25];
    if (header.versionMajor != 1 || header.versionMinor > 4)
        return Fail(name + ": unsupported LAS version " + Num(h[24]) + "." + Num(h[25]));
    header.systemId = std::string(FixedString(h + 26, 32));
    header.software = std::string(FixedString(h + 58, 32));
    const std::size_t headerSize = Load<std::uint16_t>(h + 94);
    header.pointDataOffset = Load<std::uint32_t>(h + 96);
    const std::uint8_t formatByte = h[104];
    if (formatByte & 0xC0) return Fail(LazHint(name));  // LASzip sets the top bits
    header.pointFormat = formatByte;
    header.recordLength = Load<std::uint16_t>(h + 105);
    header.pointCount = Load<std::uint32_t>(h + 107);
    for (int a = 0; a < 3; ++a) {
        header.scale[a] = Load<double>(h + 131 + 8 * a);
        header.offset[a] = Load<double>(h + 155 + 8 * a);
        header.max[a] = Load<double>(h + 179 + 16 * a);
        header.min[a] = Load<double>(h + 187 + 16 * a);
    }
    if (headerSize < kMinHeaderSize || headerSize > bytes.size())
        return Fail(name + ": header size " + Num(headerSize) + " is outside 227.." + Num(bytes.size()));
    if (header.versionMinor >= 4) {
        if (headerSize < 375) return Fail(name + ": LAS 1.4 header size " + Num(headerSize) + " is below 375");
        const std::uint64_t extended = Load<std::uint64_t>(h + 247);
        if (extended != 0) header.pointCount = extended;
    }
    if (header.pointDataOffset < headerSize || header.pointDataOffset > bytes.size())
        return Fail(name + ": point data offset " + Num(header.pointDataOffset) + " is outside " + Num(headerSize) +
                    ".." + Num(bytes.size()));
    if (header.pointFormat > 10) return Fail(name + ": unsupported point format " + Num(header.pointFormat));
    const LasLayout layout = LasLayout::For(header.pointFormat);
    if (header.recordLength < layout.size)
        return Fail(name + ": point format " + Num(header.pointFormat) + " needs records of " + Num(layout.size) +
                    " bytes, header says " + Num(header.recordLength));
    const char axis[] = {'x', 'y', 'z'};
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(header.scale[a]) || header.scale[a] == 0.0)
            return Fail(name + ": " + axis[a] + " scale is " + std::to_string(header.scale[a]));
        if (!std::isfinite(header.offset[a]))
            return Fail(name + ": " + axis[a] + " offset is not finite");
    }
    return header;
}

Result<LasHeader> ReadLasHeader(const std::filesystem::path& path) {
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    return DecodeLasHeader(AsUnsigned(file->Bytes()), path.string());
}

Result<PointCloud> DecodeLas(std::span<const std::uint8_t> bytes, const std::string& name,
                             const ReadOptions& options) {
    auto parsed = DecodeLasHeader(bytes, name);
    if (!parsed) return Fail(parsed.error());
    const LasHeader& header = *parsed;
    const std::uint8_t* h = bytes.data();
    const std::size_t headerSize = Load<std::uint16_t>(h + 94);

    PointCloud cloud;
    // VLRs sit between the header and the point data.
    const std::uint32_t vlrCount = Load<std::uint32_t>(h + 100);
    std::size_t at = headerSize;
    for (std::uint32_t v = 0; v < vlrCount; ++v) {
        if (at + kVlrHeaderSize > header.pointDataOffset) {
            if (options.warn) options.warn(name + ": VLR " + Num(v) + " of " + Num(vlrCount) + " runs into the point data; rest ignored");
            break;
        }
        const std::string_view userId = FixedString(h + at + 2, 16);
        const std::uint16_t recordId = Load<std::uint16_t>(h + at + 18);
        const std::size_t length = Load<std::uint16_t>(h + at + 20);
        if (userId == "laszip encoded") return Fail(LazHint(name));
        at += kVlrHeaderSize;
        if (at + length > header.pointDataOffset) {
            if (options.warn) options.warn(name + ": VLR " + Num(v) + " of " + Num(vlrCount) + " runs into the point data; rest ignored");
            break;
        }
        KeepCrsRecord(userId, recordId, h + at, length, cloud.crs);
        at += length;
    }

    const std::uint64_t available = (bytes.size() - header.pointDataOffset) / header.recordLength;
    if (header.pointCount > available)
        return Fail(name + ": header promises " + Num(header.pointCount) + " points, file ends after " + Num(available));
    const std::size_t n = std::size_t(header.pointCount);
    const std::uint8_t* records = h + header.pointDataOffset;

    // LAS 1.4 EVLRs after the point data may carry the WKT.
    if (header.versionMinor >= 4) {
        std::uint64_t evlrAt = Load<std::uint64_t>(h + 235);
        const std::uint32_t evlrCount = Load<std::uint32_t>(h + 243);
        for (std::uint32_t v = 0; v < evlrCount && evlrAt != 0; ++v) {
            if (evlrAt > bytes.size() || bytes.size() - evlrAt < kEvlrHeaderSize) {
                if (options.warn) options.warn(name + ": EVLR " + Num(v) + " lies past the end of the file; ignored");
                break;
            }
            const std::uint8_t* e = h + evlrAt;
            const std::uint64_t length = Load<std::uint64_t>(e + 20);
            if (length > bytes.size() - evlrAt - kEvlrHeaderSize) {
                if (options.warn) options.warn(name + ": EVLR " + Num(v) + " runs past the end of the file; ignored");
                break;
            }
            KeepCrsRecord(FixedString(e + 2, 16), Load<std::uint16_t>(e + 18), e + kEvlrHeaderSize,
                          std::size_t(length), cloud.crs);
            evlrAt += kEvlrHeaderSize + length;
        }
    }

    const LasLayout layout = LasLayout::For(header.pointFormat);
    // Origin: the header's bounds centre when it is sane, else the first point; rounded
    // to a metre so that offsets stay readable.
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    bool boundsSane = true;
    for (int a = 0; a < 3; ++a)
        boundsSane = boundsSane && std::isfinite(header.min[a]) && std::isfinite(header.max[a]) &&
                     header.min[a] <= header.max[a] && std::abs(header.min[a]) < 1e12 && std::abs(header.max[a]) < 1e12;
    for (int a = 0; a < 3; ++a) {
        if (boundsSane) origin[a] = std::round(0.5 * (header.min[a] + header.max[a]));
        else if (n > 0) origin[a] = std::round(double(Load<std::int32_t>(records + 4 * a)) * header.scale[a] + header.offset[a]);
    }
    cloud.origin = origin;
    Transform t;
    for (int a = 0; a < 3; ++a) t.scale[a] = header.scale[a], t.shift[a] = header.offset[a] - origin[a];

    cloud.Resize(n);
    auto column = [&](const char* columnName, ScalarType type) {
        cloud.attributes.emplace_back(columnName, type, n);
        return &cloud.attributes.back();
    };
    // Reserve attribute slots first: emplace_back may move earlier attributes.
    cloud.attributes.reserve(9);
    Columns c{};
    c.x = cloud.x.data(), c.y = cloud.y.data(), c.z = cloud.z.data();
    c.intensity = column("intensity", ScalarType::UInt16)->As<std::uint16_t>().data();
    c.returnNumber = column("return_number", ScalarType::UInt8)->As<std::uint8_t>().data();
    c.numberOfReturns = column("number_of_returns", ScalarType::UInt8)->As<std::uint8_t>().data();
    c.classification = column("classification", ScalarType::UInt8)->As<std::uint8_t>().data();
    c.userData = column("user_data", ScalarType::UInt8)->As<std::uint8_t>().data();
    c.pointSourceId = column("point_source_id", ScalarType::UInt16)->As<std::uint16_t>().data();
    c.scanAngle = column("scan_angle", ScalarType::Float32)->As<float>().data();
    if (layout.gpsTime >= 0) c.gpsTime = column("gps_time", ScalarType::Float64)->As<double>().data();
    if (layout.nir >= 0) c.nir = column("nir", ScalarType::UInt16)->As<std::uint16_t>().data();
    int rgbShift = 0;
    if (layout.rgb >= 0) {
        cloud.rgba.resize(n);
        c.rgba = cloud.rgba.data();
        rgbShift = UsesSixteenBitColour(records, header.recordLength, n, layout.rgb) ? 8 : 0;
        if (rgbShift == 0 && n > 0 && options.warn)
            options.warn(name + ": colour values are all below 256; read as 8-bit");
    }

    // Blocks of a few million points: progress between blocks, threads within one.
    const DecodeFn decode = PickDecoder(layout);
    constexpr std::size_t kBlock = std::size_t(1) << 22;
    constexpr std::size_t kSlice = std::size_t(1) << 16;
    for (std::size_t block = 0; block < n; block += kBlock) {
        const std::size_t blockEnd = std::min(n, block + kBlock);
        const std::int64_t slices = std::int64_t((blockEnd - block + kSlice - 1) / kSlice);
#pragma omp parallel for schedule(static)
        for (std::int64_t s = 0; s < slices; ++s) {
            const std::size_t begin = block + std::size_t(s) * kSlice;
            decode(records, header.recordLength, layout, t, rgbShift, c, begin, std::min(blockEnd, begin + kSlice));
        }
        ReportProgress(options.progress, "reading " + name, double(blockEnd) / double(n));
    }
    return cloud;
}

Result<PointCloud> ReadLas(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string name = path.string();
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    if (ext == ".laz") return Fail(LazHint(name));
    return DecodeLas(AsUnsigned(file->Bytes()), name, options);
}

}  // namespace lucent::io
