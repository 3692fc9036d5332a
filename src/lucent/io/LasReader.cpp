#include "lucent/io/LasReader.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>

#include "lucent/io/ByteReader.h"
#include "lucent/io/ByteSource.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/LasExtraBytes.h"
#include "lucent/io/LasFormat.h"
#include "lucent/io/laz/LazChunkReader.h"

namespace lucent::io {
namespace {

constexpr std::size_t kMinHeaderSize = 227;  // LAS 1.0-1.2
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::size_t kEvlrHeaderSize = 60;
// LAZ columns are first sized for at most this many points per compressed byte (real
// files hold well under one; identical points compress to ~0.01 bit each but are rare),
// so that a header's count alone never sizes an allocation.
constexpr std::uint64_t kPlausibleLazPointsPerByte = 4;

std::string Num(std::uint64_t v) { return std::to_string(v); }

// The point columns decoded in one pass over the records. Pointers are null for
// columns the format lacks or the caller did not ask for; the loop below is
// instantiated per format family and tests the others (the same way for every point,
// so the branches cost next to nothing).
struct Columns {
    float *x = nullptr, *y = nullptr, *z = nullptr;
    std::uint16_t* intensity = nullptr;
    std::uint8_t *returnNumber = nullptr, *numberOfReturns = nullptr, *classification = nullptr, *userData = nullptr;
    std::uint16_t* pointSourceId = nullptr;
    float* scanAngle = nullptr;
    double* gpsTime = nullptr;
    std::uint32_t* rgba = nullptr;
    std::uint16_t* nir = nullptr;
};

struct Transform {
    std::array<double, 3> scale, shift;  // local = X * scale + shift, shift = offset - origin
};

template <bool kExtended, bool kGps, bool kRgb, bool kNir>
void DecodeRange(const std::uint8_t* records, std::size_t stride, const LasLayout& layout,
                 const Transform& t, int rgbShift, const Columns& c, std::size_t begin,
                 std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
        const std::uint8_t* r = records + (i - begin) * stride;  // records: the record of row `begin`
        c.x[i] = float(double(Load<std::int32_t>(r + 0)) * t.scale[0] + t.shift[0]);
        c.y[i] = float(double(Load<std::int32_t>(r + 4)) * t.scale[1] + t.shift[1]);
        c.z[i] = float(double(Load<std::int32_t>(r + 8)) * t.scale[2] + t.shift[2]);
        if (c.intensity) c.intensity[i] = Load<std::uint16_t>(r + 12);
        const std::uint8_t returns = r[14];
        if constexpr (kExtended) {
            if (c.returnNumber) c.returnNumber[i] = returns & 0x0F, c.numberOfReturns[i] = returns >> 4;
            if (c.classification) c.classification[i] = r[16];
            if (c.userData) c.userData[i] = r[17];
            if (c.scanAngle) c.scanAngle[i] = float(Load<std::int16_t>(r + 18)) * 0.006f;
            if (c.pointSourceId) c.pointSourceId[i] = Load<std::uint16_t>(r + 20);
        } else {
            if (c.returnNumber) c.returnNumber[i] = returns & 0x07, c.numberOfReturns[i] = (returns >> 3) & 0x07;
            if (c.classification) c.classification[i] = r[15] & 0x1F;
            if (c.scanAngle) c.scanAngle[i] = float(std::int8_t(r[16]));
            if (c.userData) c.userData[i] = r[17];
            if (c.pointSourceId) c.pointSourceId[i] = Load<std::uint16_t>(r + 18);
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
DecodeFn PickDecoder(const LasLayout& l, const PointFields& f) {
    const bool gps = l.gpsTime >= 0 && f.gpsTime, rgb = l.rgb >= 0 && f.colour, nir = l.nir >= 0 && f.nir;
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

// Extra bytes Lucent reads: the normals (nx, ny, nz, all three) and curvature, each a
// float or double inside the record. Offsets are from the record's start.
struct ExtraFloats {
    const ExtraBytesField* normals[3] = {};
    const ExtraBytesField* curvature = nullptr;
    std::size_t start = 0;
};

ExtraFloats FindExtraFloats(const std::vector<ExtraBytesField>& fields, std::size_t standard, std::size_t recordLength) {
    ExtraFloats e;
    e.start = standard;
    const char* names[3] = {"nx", "ny", "nz"};
    for (const auto& f : fields) {
        if ((f.type != 9 && f.type != 10) || standard + f.offset + f.size > recordLength) continue;
        for (int a = 0; a < 3; ++a)
            if (f.name == names[a]) e.normals[a] = &f;
        if (f.name == "curvature") e.curvature = &f;
    }
    if (!e.normals[0] || !e.normals[1] || !e.normals[2]) e.normals[0] = e.normals[1] = e.normals[2] = nullptr;
    return e;
}

inline float ExtraValue(const std::uint8_t* record, std::size_t start, const ExtraBytesField& f) {
    const std::uint8_t* p = record + start + f.offset;
    const double v = f.type == 9 ? double(Load<float>(p)) : Load<double>(p);
    return float(v * f.scale + f.add);
}

void DecodeExtraFloats(const std::uint8_t* records, std::size_t stride, const ExtraFloats& e, float* const normals[3],
                       float* curvature, std::size_t first, std::size_t count) {
    if (e.normals[0])
        for (std::size_t i = 0; i < count; ++i)
            for (int a = 0; a < 3; ++a) normals[a][first + i] = ExtraValue(records + i * stride, e.start, *e.normals[a]);
    if (e.curvature)
        for (std::size_t i = 0; i < count; ++i) curvature[first + i] = ExtraValue(records + i * stride, e.start, *e.curvature);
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

}  // namespace

namespace {

// The header from its first bytes (`head`, up to 375 of them) and the file's size.
Result<LasHeader> ParseHeader(std::span<const std::uint8_t> head, std::uint64_t fileSize, const std::string& name) {
    if (head.size() < 4 || std::memcmp(head.data(), "LASF", 4) != 0)
        return Fail(name + ": not a LAS file (no LASF signature)");
    if (fileSize < kMinHeaderSize)
        return Fail(name + ": file is " + Num(fileSize) + " bytes, too short for a LAS header (227)");
    const std::uint8_t* h = head.data();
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
    header.compressed = (formatByte & 0xC0) != 0;  // LASzip sets bit 7 (early versions bit 6)
    header.pointFormat = formatByte & 0x3F;
    header.recordLength = Load<std::uint16_t>(h + 105);
    header.pointCount = Load<std::uint32_t>(h + 107);
    for (int a = 0; a < 3; ++a) {
        header.scale[a] = Load<double>(h + 131 + 8 * a);
        header.offset[a] = Load<double>(h + 155 + 8 * a);
        header.max[a] = Load<double>(h + 179 + 16 * a);
        header.min[a] = Load<double>(h + 187 + 16 * a);
    }
    if (headerSize < kMinHeaderSize || headerSize > fileSize)
        return Fail(name + ": header size " + Num(headerSize) + " is outside 227.." + Num(fileSize));
    header.headerSize = headerSize;
    header.vlrCount = Load<std::uint32_t>(h + 100);
    if (header.versionMinor >= 4) {
        if (headerSize < 375 || head.size() < 375) return Fail(name + ": LAS 1.4 header size " + Num(headerSize) + " is below 375");
        header.evlrOffset = Load<std::uint64_t>(h + 235);
        header.evlrCount = Load<std::uint32_t>(h + 243);
        const std::uint64_t extended = Load<std::uint64_t>(h + 247);
        if (extended != 0) header.pointCount = extended;
    }
    if (header.pointDataOffset < headerSize || header.pointDataOffset > fileSize)
        return Fail(name + ": point data offset " + Num(header.pointDataOffset) + " is outside " + Num(headerSize) +
                    ".." + Num(fileSize));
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

// The VLRs between the header and the point data: coordinate system records into `crs`,
// the LASzip VLR (a LAZ file) parsed into `laszip`.
Result<void> ReadVlrs(ByteSource& source, const LasHeader& header, const std::string& name, const ReadOptions& options,
                      CoordinateSystem* crs, std::optional<laz::LaszipVlr>& laszip,
                      std::vector<std::vector<std::uint8_t>>* raw = nullptr, std::vector<ExtraBytesField>* extras = nullptr) {
    auto preamble = source.View(0, std::size_t(header.pointDataOffset), name);
    if (!preamble) return Fail(preamble.error());
    const std::uint8_t* h = preamble->data();
    std::size_t at = header.headerSize;
    for (std::uint32_t v = 0; v < header.vlrCount; ++v) {
        if (at + kVlrHeaderSize > header.pointDataOffset) {
            if (options.warn) options.warn(name + ": VLR " + Num(v) + " of " + Num(header.vlrCount) + " runs into the point data; rest ignored");
            break;
        }
        const std::string_view userId = FixedString(h + at + 2, 16);
        const std::uint16_t recordId = Load<std::uint16_t>(h + at + 18);
        const std::size_t length = Load<std::uint16_t>(h + at + 20);
        at += kVlrHeaderSize;
        if (at + length > header.pointDataOffset) {
            if (options.warn) options.warn(name + ": VLR " + Num(v) + " of " + Num(header.vlrCount) + " runs into the point data; rest ignored");
            break;
        }
        if (userId == laz::kLaszipUserId && recordId == laz::kLaszipRecordId) {
            auto parsed = laz::ParseLaszipVlr({h + at, length}, name);
            if (!parsed) return Fail(parsed.error());
            laszip = std::move(*parsed);
        } else {
            if (crs) KeepCrsRecord(userId, recordId, h + at, length, *crs);
            if (extras && userId == "LASF_Spec" && recordId == kExtraBytesRecordId) *extras = ParseExtraBytes({h + at, length});
            if (raw) raw->emplace_back(h + at - kVlrHeaderSize, h + at + length);
        }
        at += length;
    }
    if (header.compressed && !laszip)
        return Fail(name + ": point format byte marks the points compressed (LAZ) but there is no LASzip VLR");
    if (header.compressed)
        LUCENT_TRY(laz::CheckAgainstHeader(*laszip, header.pointFormat, header.recordLength, name));
    return {};
}

Result<LasHeader> ReadHeader(ByteSource& source, const std::string& name) {
    auto head = source.View(0, std::size_t(std::min<std::uint64_t>(source.Size(), 375)), name);
    if (!head) return Fail(head.error());
    auto header = ParseHeader(*head, source.Size(), name);
    if (!header || !header->compressed) return header;
    std::optional<laz::LaszipVlr> laszip;
    LUCENT_TRY(ReadVlrs(source, *header, name, {}, nullptr, laszip));
    header->laszip = laz::Describe(*laszip);
    return header;
}

std::uint64_t LazDataEnd(const LasHeader& header, std::uint64_t fileSize);

laz::LazPointData LazLayout(const LasHeader& header, const laz::LaszipVlr& vlr, std::uint64_t fileSize) {
    laz::LazPointData data;
    data.vlr = vlr;
    data.pointDataOffset = header.pointDataOffset;
    data.dataEnd = LazDataEnd(header, fileSize);
    data.pointCount = header.pointCount;
    data.recordLength = header.recordLength;
    return data;
}

// Where the point data of a LAZ file ends: at the first EVLR when it follows the points,
// else at the end of the file.
std::uint64_t LazDataEnd(const LasHeader& header, std::uint64_t fileSize) {
    if (header.evlrCount > 0 && header.evlrOffset > header.pointDataOffset && header.evlrOffset <= fileSize)
        return header.evlrOffset;
    return fileSize;
}

// Everything but the points that turning a file's records into columns needs: the
// header, the extra bytes, the CRS (VLRs and EVLRs) and the origin. Shared by the whole
// read (Decode) and the block-by-block one (StreamBlocks).
struct RecordPlan {
    LasHeader header;
    LasLayout layout;
    std::vector<ExtraBytesField> extras;
    std::optional<laz::LaszipVlr> laszip;
    CoordinateSystem crs;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Transform t{};
    PointFields fields;  // the columns asked for
    DecodeFn decode = nullptr;

    ExtraFloats Extra() const {
        return fields.normals ? FindExtraFloats(extras, layout.size, header.recordLength) : ExtraFloats{};
    }
    bool Colour() const { return layout.rgb >= 0 && fields.colour; }
};

Result<RecordPlan> PlanRecords(ByteSource& source, const std::string& name, const ReadOptions& options) {
    auto parsed = ReadHeader(source, name);
    if (!parsed) return Fail(parsed.error());
    RecordPlan plan;
    plan.header = *parsed;
    const LasHeader& header = plan.header;
    LUCENT_TRY(ReadVlrs(source, header, name, options, &plan.crs, plan.laszip, nullptr, &plan.extras));
    const bool compressed = header.compressed;
    if (!compressed) {
        const std::uint64_t available = (source.Size() - header.pointDataOffset) / header.recordLength;
        if (header.pointCount > available)
            return Fail(name + ": header promises " + Num(header.pointCount) + " points, file ends after " + Num(available));
    }

    // LAS 1.4 EVLRs after the point data may carry the WKT.
    std::uint64_t evlrAt = header.evlrOffset;
    for (std::uint32_t v = 0; v < header.evlrCount && evlrAt != 0; ++v) {
        if (evlrAt > source.Size() || source.Size() - evlrAt < kEvlrHeaderSize) {
            if (options.warn) options.warn(name + ": EVLR " + Num(v) + " lies past the end of the file; ignored");
            break;
        }
        auto e = source.View(evlrAt, kEvlrHeaderSize, name);
        if (!e) return Fail(e.error());
        const std::uint64_t length = Load<std::uint64_t>(e->data() + 20);
        const std::string userId(FixedString(e->data() + 2, 16));
        const std::uint16_t recordId = Load<std::uint16_t>(e->data() + 18);
        if (length > source.Size() - evlrAt - kEvlrHeaderSize) {
            if (options.warn) options.warn(name + ": EVLR " + Num(v) + " runs past the end of the file; ignored");
            break;
        }
        if (userId == "LASF_Projection") {
            auto data = source.View(evlrAt + kEvlrHeaderSize, std::size_t(length), name);
            if (!data) return Fail(data.error());
            KeepCrsRecord(userId, recordId, data->data(), data->size(), plan.crs);
        }
        evlrAt += kEvlrHeaderSize + length;
    }

    plan.layout = LasLayout::For(header.pointFormat);
    // Origin: the header's bounds centre when it is sane, else the first point; rounded
    // to a metre so that offsets stay readable. A LAZ file's first point is stored raw
    // at the start of its first chunk (after the 8-byte chunk table position).
    bool boundsSane = true;
    for (int a = 0; a < 3; ++a)
        boundsSane = boundsSane && std::isfinite(header.min[a]) && std::isfinite(header.max[a]) &&
                     header.min[a] <= header.max[a] && std::abs(header.min[a]) < 1e12 && std::abs(header.max[a]) < 1e12;
    if (boundsSane) {
        for (int a = 0; a < 3; ++a) plan.origin[a] = std::round(0.5 * (header.min[a] + header.max[a]));
    } else if (header.pointCount > 0) {
        const std::uint64_t firstAt =
            header.pointDataOffset + (compressed && plan.laszip->compressor != laz::Compressor::Pointwise ? 8 : 0);
        auto first = source.View(firstAt, 12, name);
        if (!first) return Fail(first.error());
        for (int a = 0; a < 3; ++a)
            plan.origin[a] = std::round(double(Load<std::int32_t>(first->data() + 4 * a)) * header.scale[a] + header.offset[a]);
    }
    for (int a = 0; a < 3; ++a) plan.t.scale[a] = header.scale[a], plan.t.shift[a] = header.offset[a] - plan.origin[a];
    plan.fields = options.fields;
    plan.decode = PickDecoder(plan.layout, plan.fields);
    return plan;
}

// The cloud's columns for the plan's records, `rows` of each: positions, the attribute
// columns asked for (always in this order), rgba, normals and curvature from the extra
// bytes. The columns are zero-filled in parallel, one column per thread at a time: at
// ~40 bytes a point that pass over fresh memory (page faults included) would otherwise
// be one thread's work before any decoding starts.
void AddColumns(PointCloud& cloud, const RecordPlan& plan, std::size_t rows) {
    const LasLayout& layout = plan.layout;
    const PointFields& f = plan.fields;
    cloud.origin = plan.origin;
    auto column = [&](bool wanted, const char* columnName, ScalarType type) {
        if (wanted) cloud.attributes.emplace_back(columnName, type, 0);
    };
    // Reserve attribute slots first: emplace_back may move earlier attributes.
    cloud.attributes.reserve(10);
    column(f.intensity, "intensity", ScalarType::UInt16);
    column(f.returns, "return_number", ScalarType::UInt8);
    column(f.returns, "number_of_returns", ScalarType::UInt8);
    column(f.classification, "classification", ScalarType::UInt8);
    column(f.userData, "user_data", ScalarType::UInt8);
    column(f.pointSource, "point_source_id", ScalarType::UInt16);
    column(f.scanAngle, "scan_angle", ScalarType::Float32);
    column(layout.gpsTime >= 0 && f.gpsTime, "gps_time", ScalarType::Float64);
    column(layout.nir >= 0 && f.nir, "nir", ScalarType::UInt16);
    const ExtraFloats extra = plan.Extra();
    column(extra.curvature != nullptr, "curvature", ScalarType::Float32);

    std::vector<std::function<void()>> resizes = {[&] { cloud.x.resize(rows); }, [&] { cloud.y.resize(rows); },
                                                  [&] { cloud.z.resize(rows); }};
    if (plan.Colour()) resizes.emplace_back([&] { cloud.rgba.resize(rows); });
    if (extra.normals[0])
        for (auto* normal : {&cloud.nx, &cloud.ny, &cloud.nz}) resizes.emplace_back([normal, rows] { normal->resize(rows); });
    for (Attribute& a : cloud.attributes) resizes.emplace_back([&a, rows] { a.Resize(rows); });
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t k = 0; k < std::int64_t(resizes.size()); ++k) resizes[std::size_t(k)]();
}

// What the layered LAZ decoder must decode for the plan's columns. No column comes from
// the flags byte (classification flags, scan direction, edge of flight line), so its
// layer is never needed.
laz::ChunkRequest RequestFor(const RecordPlan& plan) {
    const PointFields& f = plan.fields;
    laz::ChunkRequest r;
    r.flags = false;
    r.classification = f.classification;
    r.intensity = f.intensity;
    r.scanAngle = f.scanAngle;
    r.userData = f.userData;
    r.pointSource = f.pointSource;
    r.gpsTime = f.gpsTime;
    r.rgb = f.colour;
    r.nir = f.nir;
    const ExtraFloats extra = plan.Extra();
    r.extraBytes = extra.normals[0] != nullptr || extra.curvature != nullptr;
    return r;
}

// Where the records of a cloud made by AddColumns go; bind again after it is resized.
struct BoundColumns {
    Columns c{};
    float* normals[3] = {};
    float* curvature = nullptr;
};

// The values of the attribute column `columnName`, or null when the cloud lacks it.
template <class T>
T* ColumnData(PointCloud& cloud, const char* columnName) {
    Attribute* a = cloud.FindAttribute(columnName);
    return a ? a->As<T>().data() : nullptr;
}

BoundColumns Bind(PointCloud& cloud, const RecordPlan& plan) {
    const ExtraFloats extra = plan.Extra();
    BoundColumns b;
    Columns& c = b.c;
    c.x = cloud.x.data(), c.y = cloud.y.data(), c.z = cloud.z.data();
    c.intensity = ColumnData<std::uint16_t>(cloud, "intensity");
    c.returnNumber = ColumnData<std::uint8_t>(cloud, "return_number");
    c.numberOfReturns = ColumnData<std::uint8_t>(cloud, "number_of_returns");
    c.classification = ColumnData<std::uint8_t>(cloud, "classification");
    c.userData = ColumnData<std::uint8_t>(cloud, "user_data");
    c.pointSourceId = ColumnData<std::uint16_t>(cloud, "point_source_id");
    c.scanAngle = ColumnData<float>(cloud, "scan_angle");
    c.gpsTime = ColumnData<double>(cloud, "gps_time");
    c.nir = ColumnData<std::uint16_t>(cloud, "nir");
    if (plan.Colour()) c.rgba = cloud.rgba.data();
    if (extra.normals[0]) b.normals[0] = cloud.nx.data(), b.normals[1] = cloud.ny.data(), b.normals[2] = cloud.nz.data();
    if (extra.curvature) b.curvature = ColumnData<float>(cloud, "curvature");
    return b;
}

// Records [0, count) into rows [first, first + count) of the bound columns.
void DecodeInto(const RecordPlan& plan, const ExtraFloats& extra, int rgbShift, const BoundColumns& b,
                const std::uint8_t* records, std::size_t first, std::size_t count) {
    plan.decode(records, plan.header.recordLength, plan.layout, plan.t, rgbShift, b.c, first, first + count);
    DecodeExtraFloats(records, plan.header.recordLength, extra, b.normals, b.curvature, first, count);
}

void WarnWaveform(const LasHeader& header, const std::string& name, const ReadOptions& options) {
    const bool waveform = header.pointFormat == 4 || header.pointFormat == 5 || header.pointFormat >= 9;
    if (waveform && options.warn)
        options.warn(name + ": point format " + Num(header.pointFormat) + ": the points are read, their waveform packets skipped");
}

Result<PointCloud> Decode(ByteSource& source, const std::string& name, const ReadOptions& options) {
    auto planned = PlanRecords(source, name, options);
    if (!planned) return Fail(planned.error());
    const RecordPlan& plan = *planned;
    const LasHeader& header = plan.header;
    const LasLayout& layout = plan.layout;
    const bool compressed = header.compressed;
    const std::size_t n = std::size_t(header.pointCount);

    PointCloud cloud;
    cloud.crs = plan.crs;
    // A LAZ header's count is checked only by decoding, so the columns start at what
    // the compressed bytes can plausibly hold and grow if they hold more.
    std::size_t rows = n;
    if (compressed) {
        const std::uint64_t bytes = LazDataEnd(header, source.Size()) - header.pointDataOffset;
        rows = std::size_t(std::min<std::uint64_t>(n, bytes * kPlausibleLazPointsPerByte + (1u << 16)));
    }
    AddColumns(cloud, plan, rows);
    BoundColumns bound = Bind(cloud, plan);
    const ExtraFloats extra = plan.Extra();

    const std::size_t stride = header.recordLength;
    int rgbShift = 0;
    WarnWaveform(header, name, options);
    if (compressed) {
        const laz::LazPointData data = LazLayout(header, *plan.laszip, source.Size());
        const laz::ChunkRequest request = RequestFor(plan);
        // Colour depth as for LAS: 16-bit once any value exceeds 255. Each chunk, decoded
        // in any order, converts its colours by what it shows itself: shifted when it
        // holds a value above 255, else as 8-bit (and remembered). If any chunk was
        // 16-bit, the 8-bit ones are then made black, which is exactly what the 16-bit
        // shift makes of values below 256: the same colours as reading the file in order.
        std::atomic<bool> sixteenBit{false};
        std::mutex eightBitMutex;
        std::vector<std::pair<std::uint64_t, std::size_t>> eightBitChunks;  // first row, count
        auto grow = [&](std::uint64_t, std::uint64_t through) {
            if (through <= cloud.Size()) return;
            cloud.Resize(std::size_t(std::min<std::uint64_t>(n, std::max<std::uint64_t>(through, 2 * std::uint64_t(cloud.Size())))));
            bound = Bind(cloud, plan);
        };
        auto sink = [&](std::uint64_t first, const std::uint8_t* records, std::size_t count) {
            int shift = 0;
            if (bound.c.rgba) {
                if (UsesSixteenBitColour(records, stride, count, layout.rgb)) {
                    shift = 8;
                    sixteenBit = true;
                } else {
                    const std::lock_guard<std::mutex> lock(eightBitMutex);
                    eightBitChunks.emplace_back(first, count);
                }
            }
            DecodeInto(plan, extra, shift, bound, records, std::size_t(first), count);
        };
        // Large batches: the threads meet only at their ends, and nothing is kept per batch.
        constexpr std::uint64_t kBatchRecordBytes = std::uint64_t(256) << 20;
        LUCENT_TRY(laz::DecodeLazPoints(source, data, request, {}, name, grow, sink, options.warn, options.progress, kBatchRecordBytes));
        if (sixteenBit) {
            rgbShift = 8;
            const auto chunks = std::int64_t(eightBitChunks.size());
#pragma omp parallel for schedule(dynamic, 1)
            for (std::int64_t k = 0; k < chunks; ++k) {
                const auto [first, count] = eightBitChunks[std::size_t(k)];
                std::fill_n(bound.c.rgba + first, count, PackRgb(0, 0, 0));
            }
        }
    } else {
        // Blocks of ~8 MiB read in turn, each decoded by all threads. Colour starts as
        // 8-bit-in-16; the first value above 255 switches to 16-bit. Earlier blocks' colour
        // values were all below 256, so in 16-bit terms they are black.
        const std::size_t blockRecords = BlockRecords(stride);
        constexpr std::size_t kSlice = std::size_t(1) << 14;
        for (std::size_t block = 0; block < n; block += blockRecords) {
            const std::size_t count = std::min(n - block, blockRecords);
            auto bytes = source.View(header.pointDataOffset + std::uint64_t(block) * stride, count * stride, name);
            if (!bytes) return Fail(bytes.error());
            const std::uint8_t* records = bytes->data();
            if (bound.c.rgba && rgbShift == 0 && UsesSixteenBitColour(records, stride, count, layout.rgb)) {
                rgbShift = 8;
                std::fill(bound.c.rgba, bound.c.rgba + block, PackRgb(0, 0, 0));
            }
            const std::int64_t slices = std::int64_t((count + kSlice - 1) / kSlice);
#pragma omp parallel for schedule(static)
            for (std::int64_t sl = 0; sl < slices; ++sl) {
                const std::size_t begin = std::size_t(sl) * kSlice, end = std::min(count, begin + kSlice);
                DecodeInto(plan, extra, rgbShift, bound, records + begin * stride, block + begin, end - begin);
            }
            ReportProgress(options.progress, "reading " + name, double(block + count) / double(n));
        }
    }
    if (plan.Colour() && rgbShift == 0 && n > 0 && options.warn)
        options.warn(name + ": colour values are all below 256; read as 8-bit");
    return cloud;
}

Result<void> StreamRecords(ByteSource& source, const std::string& name, const RecordConsumer& consume, const ReadOptions& options) {
    auto parsed = ReadHeader(source, name);
    if (!parsed) return Fail(parsed.error());
    const LasHeader header = *parsed;
    std::optional<laz::LaszipVlr> laszip;
    LUCENT_TRY(ReadVlrs(source, header, name, options, nullptr, laszip));
    const std::size_t stride = header.recordLength;
    const std::uint64_t n = header.pointCount;
    if (!header.compressed) {
        const std::uint64_t available = (source.Size() - header.pointDataOffset) / stride;
        if (n > available) return Fail(name + ": header promises " + Num(n) + " points, file ends after " + Num(available));
        const std::size_t blockRecords = BlockRecords(stride);
        const std::uint64_t rangeEnd = std::min(n, options.endRecord);
        for (std::uint64_t block = std::min(options.firstRecord, rangeEnd); block < rangeEnd; block += blockRecords) {
            const std::size_t count = std::size_t(std::min<std::uint64_t>(rangeEnd - block, blockRecords));
            auto bytes = source.View(header.pointDataOffset + block * stride, count * stride, name);
            if (!bytes) return Fail(bytes.error());
            LUCENT_TRY(consume(bytes->data(), count));
            ReportProgress(options.progress, "reading " + name, double(block + count) / double(rangeEnd));
        }
        return {};
    }
    if (header.pointFormat >= 9 && options.warn)
        options.warn(name + ": point format " + Num(header.pointFormat) + ": waveform packets skipped (their descriptors are zero in the records)");
    // Chunks decode concurrently into their place in one batch's buffer, whose records in
    // the range are handed on, in order, before the next batch starts. Chunks wholly
    // outside the range are skipped where the chunk table allows.
    const laz::LazPointData data = LazLayout(header, *laszip, source.Size());
    const laz::PointRange range{options.firstRecord, options.endRecord};
    std::vector<std::uint8_t> batch;
    std::uint64_t batchFirst = 0, batchEnd = 0;
    Result<void> status;
    auto flush = [&] {
        const std::uint64_t from = std::max(batchFirst, range.first), to = std::min(batchEnd, range.end);
        if (status && to > from) status = consume(batch.data() + (from - batchFirst) * stride, std::size_t(to - from));
    };
    auto next = [&](std::uint64_t first, std::uint64_t end) {
        flush();
        batchFirst = first;
        batchEnd = end;
        batch.resize(std::size_t(end - first) * stride);
    };
    auto sink = [&](std::uint64_t first, const std::uint8_t* records, std::size_t count) {
        std::memcpy(batch.data() + (first - batchFirst) * stride, records, count * stride);
    };
    LUCENT_TRY(laz::DecodeLazPoints(source, data, {}, range, name, next, sink, options.warn, options.progress));
    flush();
    return status;
}

// Whether a colour value of the records in `range`'s record range exceeds 255; stops at
// the first that does.
Result<bool> ScanColourDepth(ByteSource& source, const std::string& name, const RecordPlan& plan, const ReadOptions& range) {
    if (plan.layout.rgb < 0) return false;
    bool sixteen = false;
    auto scan = [&](const std::uint8_t* records, std::size_t count) -> Result<void> {
        if (UsesSixteenBitColour(records, plan.header.recordLength, count, plan.layout.rgb)) {
            sixteen = true;
            return Fail("found");  // stops the scan
        }
        return {};
    };
    ReadOptions quiet;
    quiet.firstRecord = range.firstRecord, quiet.endRecord = range.endRecord;
    const auto scanned = StreamRecords(source, name, scan, quiet);
    if (!scanned && !sixteen) return Fail(scanned.error());
    return sixteen;
}

// The points in blocks, each decoded into a cloud of its own (the whole read's columns,
// origin and CRS), in file order.
Result<void> StreamBlocks(ByteSource& source, const std::string& name, const ReadOptions& options,
                          const BlockVisitor& visit) {
    auto planned = PlanRecords(source, name, options);
    if (!planned) return Fail(planned.error());
    const RecordPlan& plan = *planned;
    const std::size_t stride = plan.header.recordLength;
    // The colour depth of the whole file first (unless the caller knows it), as the whole
    // read settles it: 16-bit once any value exceeds 255. The scan stops at the first such value.
    int rgbShift = 0;
    if (plan.Colour()) {
        bool sixteen = false;
        if (options.sixteenBitColour) {
            sixteen = *options.sixteenBitColour;
        } else {
            ReadOptions whole;
            auto scanned = ScanColourDepth(source, name, plan, whole);
            if (!scanned) return Fail(scanned.error());
            sixteen = *scanned;
        }
        rgbShift = sixteen ? 8 : 0;
        if (!sixteen && plan.header.pointCount > 0 && options.warn)
            options.warn(name + ": colour values are all below 256; read as 8-bit");
    }
    const ExtraFloats extra = plan.Extra();
    PointCloud block;
    block.crs = plan.crs;
    AddColumns(block, plan, 1);  // the columns asked for (Resize keeps empty ones empty)
    // StreamRecords hands on the records of the range only, from its first.
    std::uint64_t first = std::min(options.firstRecord, plan.header.pointCount);
    auto consume = [&](const std::uint8_t* all, std::size_t allCount) -> Result<void> {
        const std::uint64_t from = std::max(first, options.firstRecord);
        const std::uint64_t to = std::min(first + allCount, options.endRecord);
        if (from >= to) {
            first += allCount;
            return {};
        }
        const std::uint8_t* records = all + (from - first) * stride;
        const std::size_t count = std::size_t(to - from);
        const std::uint64_t passed = first + allCount;
        first = from;
        block.Resize(count);
        const BoundColumns bound = Bind(block, plan);
        constexpr std::size_t kSlice = std::size_t(1) << 14;
        const std::int64_t slices = std::int64_t((count + kSlice - 1) / kSlice);
#pragma omp parallel for schedule(static)
        for (std::int64_t sl = 0; sl < slices; ++sl) {
            const std::size_t begin = std::size_t(sl) * kSlice, end = std::min(count, begin + kSlice);
            DecodeInto(plan, extra, rgbShift, bound, records + begin * stride, begin, end - begin);
        }
        LUCENT_TRY(visit(block, first));
        first = passed;
        return {};
    };
    if (!plan.header.compressed) WarnWaveform(plan.header, name, options);  // StreamRecords says it for LAZ
    return StreamRecords(source, name, consume, options);
}

// The header, VLRs (but the LASzip VLR) and EVLRs as stored, for lossless conversion.
Result<LasFileParts> ReadParts(ByteSource& source, const std::string& name, const ReadOptions& options) {
    auto parsed = ReadHeader(source, name);
    if (!parsed) return Fail(parsed.error());
    const LasHeader& header = *parsed;
    LasFileParts parts;
    auto head = source.View(0, header.headerSize, name);
    if (!head) return Fail(head.error());
    parts.header.assign(head->begin(), head->end());
    std::optional<laz::LaszipVlr> laszip;
    LUCENT_TRY(ReadVlrs(source, header, name, options, nullptr, laszip, &parts.vlrs));
    std::uint64_t at = header.evlrOffset;
    for (std::uint32_t v = 0; v < header.evlrCount && at != 0; ++v) {
        if (at > source.Size() || source.Size() - at < kEvlrHeaderSize) break;
        auto e = source.View(at, kEvlrHeaderSize, name);
        if (!e) return Fail(e.error());
        const std::uint64_t length = Load<std::uint64_t>(e->data() + 20);
        if (length > source.Size() - at - kEvlrHeaderSize) break;
        auto whole = source.View(at, std::size_t(kEvlrHeaderSize + length), name);
        if (!whole) return Fail(whole.error());
        parts.evlrs.insert(parts.evlrs.end(), whole->begin(), whole->end());
        ++parts.evlrCount;
        at += kEvlrHeaderSize + length;
    }
    if (parts.evlrCount < header.evlrCount && options.warn)
        options.warn(name + ": " + Num(header.evlrCount - parts.evlrCount) + " of " + Num(header.evlrCount) +
                     " EVLRs run past the end of the file; not copied");
    return parts;
}

}  // namespace

Result<LasHeader> DecodeLasHeader(std::span<const std::uint8_t> bytes, const std::string& name) {
    return ParseHeader(bytes, bytes.size(), name);
}

Result<LasHeader> ReadLasHeader(const std::filesystem::path& path) {
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    return ReadHeader(*source, path.string());
}

Result<PointCloud> DecodeLas(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    ByteSource source = ByteSource::Memory(bytes);
    return Decode(source, name, options);
}

Result<laz::LazPointData> DecodeLazLayout(std::span<const std::uint8_t> bytes, const std::string& name) {
    ByteSource source = ByteSource::Memory(bytes);
    auto header = ReadHeader(source, name);
    if (!header) return Fail(header.error());
    if (!header->compressed) return Fail(name + ": not LAZ (the point format byte has no compression bits)");
    std::optional<laz::LaszipVlr> laszip;
    LUCENT_TRY(ReadVlrs(source, *header, name, {}, nullptr, laszip));
    return LazLayout(*header, *laszip, source.Size());
}

Result<void> DecodeLasRecords(std::span<const std::uint8_t> bytes, const std::string& name, const RecordConsumer& consume,
                              const ReadOptions& options) {
    ByteSource source = ByteSource::Memory(bytes);
    return StreamRecords(source, name, consume, options);
}

Result<void> ReadLasRecords(const std::filesystem::path& path, const RecordConsumer& consume, const ReadOptions& options) {
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    return StreamRecords(*source, path.string(), consume, options);
}

Result<LasFileParts> ReadLasParts(const std::filesystem::path& path, const ReadOptions& options) {
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    return ReadParts(*source, path.string(), options);
}

Result<void> StreamLas(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit) {
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    return StreamBlocks(*source, path.string(), options, visit);
}

Result<bool> LasColourIsSixteenBit(const std::filesystem::path& path, const ReadOptions& options) {
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    ReadOptions plain;  // every column, so the plan keeps the colour
    plain.warn = options.warn;
    auto planned = PlanRecords(*source, path.string(), plain);
    if (!planned) return Fail(planned.error());
    return ScanColourDepth(*source, path.string(), *planned, options);
}

Result<PointCloud> ReadLas(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string name = path.string();
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    return Decode(*source, name, options);
}

}  // namespace lucent::io
