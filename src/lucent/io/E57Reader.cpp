#include "lucent/io/E57Reader.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <boost/crc.hpp>
#include <Eigen/Geometry>
#include <pugixml.hpp>

#if defined(__x86_64__)
#include <nmmintrin.h>
#endif

#include "lucent/io/ByteReader.h"
#include "lucent/io/MappedFile.h"

namespace lucent::io {
namespace {

std::string Num(std::uint64_t v) { return std::to_string(v); }

// Text from the XML, made safe for a one-line message: control characters become '?',
// and it is cut to 60 bytes.
std::string Quoted(std::string_view text) {
    std::string out(text.substr(0, 60));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
    return out;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) std::uint32_t Crc32cHardware(const std::uint8_t* p, std::size_t n) {
    std::uint64_t crc = 0xFFFFFFFFu;
    for (; n >= 8; n -= 8, p += 8) crc = _mm_crc32_u64(crc, Load<std::uint64_t>(p));
    std::uint32_t c = std::uint32_t(crc);
    for (; n > 0; --n, ++p) c = _mm_crc32_u8(c, *p);
    return c ^ 0xFFFFFFFFu;
}
#endif

constexpr std::size_t kHeaderBytes = 48;
constexpr std::size_t kCrcBytes = 4;

// The file's pages: logical offsets skip the CRC word at the end of every page.
class Pages {
public:
    Pages(std::span<const std::uint8_t> bytes, std::size_t pageSize) : bytes_(bytes), page_(pageSize), payload_(pageSize - kCrcBytes) {}

    std::uint64_t LogicalSize() const { return (bytes_.size() / page_) * payload_; }
    std::optional<std::uint64_t> ToLogical(std::uint64_t physical) const {
        if (physical % page_ >= payload_) return std::nullopt;  // points into a CRC word
        return (physical / page_) * payload_ + physical % page_;
    }
    // Copies logical bytes [at, at + n) into out; false past the end.
    bool Read(std::uint64_t at, std::size_t n, std::uint8_t* out) const {
        if (at > LogicalSize() || n > LogicalSize() - at) return false;
        while (n > 0) {
            const std::uint64_t page = at / payload_, within = at % payload_;
            const std::size_t take = std::size_t(std::min<std::uint64_t>(payload_ - within, n));
            std::memcpy(out, bytes_.data() + page * page_ + within, take);
            out += take, at += take, n -= take;
        }
        return true;
    }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t page_, payload_;
};

enum class Target { X, Y, Z, Range, Azimuth, Elevation, Red, Green, Blue, Intensity, CartesianInvalid, SphericalInvalid, Discard };

struct Field {
    std::string name;
    Target target = Target::Discard;
    enum class Encoding { Float32, Float64, Integer } encoding = Encoding::Float64;
    std::int64_t minimum = 0;  // Integer / ScaledInteger raw range
    unsigned bits = 0;         // bit width of an Integer / ScaledInteger
    double scale = 1, offset = 0;
    double colourMin = 0, colourMax = 255;  // for colour fields

    // Decoding state: bytes of this field's stream not yet consumed (across packets).
    std::vector<std::uint8_t> pending;
    std::uint64_t bitPos = 0;    // within `pending`
    std::uint64_t decoded = 0;   // values written so far
};

Target TargetOf(std::string_view name) {
    if (name == "cartesianX") return Target::X;
    if (name == "cartesianY") return Target::Y;
    if (name == "cartesianZ") return Target::Z;
    if (name == "sphericalRange") return Target::Range;
    if (name == "sphericalAzimuth") return Target::Azimuth;
    if (name == "sphericalElevation") return Target::Elevation;
    if (name == "colorRed") return Target::Red;
    if (name == "colorGreen") return Target::Green;
    if (name == "colorBlue") return Target::Blue;
    if (name == "intensity") return Target::Intensity;
    if (name == "cartesianInvalidState") return Target::CartesianInvalid;
    if (name == "sphericalInvalidState") return Target::SphericalInvalid;
    return Target::Discard;
}

double FloatText(const pugi::xml_node& node, double fallback = 0) {
    if (!node) return fallback;
    const char* text = node.child_value();
    return *text ? std::strtod(text, nullptr) : 0.0;
}

Result<std::int64_t> IntegerAttribute(const pugi::xml_node& node, const char* name, std::int64_t fallback, const std::string& where) {
    const pugi::xml_attribute a = node.attribute(name);
    if (!a) return fallback;
    const std::string_view text = a.value();
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
        return Fail(where + ": " + name + " '" + Quoted(text) + "' is not an integer");
    return v;
}

struct Scan {
    std::string name;
    std::uint64_t fileOffset = 0, recordCount = 0;
    std::vector<Field> fields;
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

Result<Scan> ParseScan(const pugi::xml_node& child, std::size_t index, const std::string& name) {
    Scan scan;
    scan.name = child.child("name").child_value();
    const std::string where = name + ": scan " + Num(index + 1) + (scan.name.empty() ? "" : " (" + Quoted(scan.name) + ")");
    const pugi::xml_node points = child.child("points");
    if (!points || std::string_view(points.attribute("type").value()) != "CompressedVector")
        return Fail(where + ": no points CompressedVector");
    {
        auto offset = IntegerAttribute(points, "fileOffset", -1, where);
        if (!offset) return Fail(offset.error());
        auto count = IntegerAttribute(points, "recordCount", -1, where);
        if (!count) return Fail(count.error());
        if (*offset < 0 || *count < 0) return Fail(where + ": points lack fileOffset or recordCount");
        scan.fileOffset = std::uint64_t(*offset), scan.recordCount = std::uint64_t(*count);
    }
    if (const pugi::xml_node pose = child.child("pose")) {
        const pugi::xml_node r = pose.child("rotation"), t = pose.child("translation");
        if (r) {
            Eigen::Quaterniond q(FloatText(r.child("w"), 1), FloatText(r.child("x")), FloatText(r.child("y")), FloatText(r.child("z")));
            if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) return Fail(where + ": pose rotation is not a quaternion");
            scan.rotation = q.normalized();
        }
        if (t) scan.translation = {FloatText(t.child("x")), FloatText(t.child("y")), FloatText(t.child("z"))};
        if (!scan.translation.allFinite()) return Fail(where + ": pose translation is not finite");
    }
    const pugi::xml_node limits = child.child("colorLimits");
    for (const pugi::xml_node& f : points.child("prototype").children()) {
        Field field;
        field.name = f.name();
        field.target = TargetOf(field.name);
        const std::string_view type = f.attribute("type").value();
        const std::string fieldWhere = where + ": field " + Quoted(field.name);
        if (type == "Float") {
            field.encoding = std::string_view(f.attribute("precision").value()) == "single" ? Field::Encoding::Float32 : Field::Encoding::Float64;
        } else if (type == "Integer" || type == "ScaledInteger") {
            auto lo = IntegerAttribute(f, "minimum", std::numeric_limits<std::int64_t>::min(), fieldWhere);
            if (!lo) return Fail(lo.error());
            auto hi = IntegerAttribute(f, "maximum", std::numeric_limits<std::int64_t>::max(), fieldWhere);
            if (!hi) return Fail(hi.error());
            if (*hi < *lo) return Fail(fieldWhere + ": maximum " + std::to_string(*hi) + " is below minimum " + std::to_string(*lo));
            field.encoding = Field::Encoding::Integer;
            field.minimum = *lo;
            field.bits = unsigned(std::bit_width(std::uint64_t(*hi) - std::uint64_t(*lo)));
            if (type == "ScaledInteger") {
                field.scale = f.attribute("scale") ? f.attribute("scale").as_double() : 1.0;
                field.offset = f.attribute("offset") ? f.attribute("offset").as_double() : 0.0;
                if (!std::isfinite(field.scale) || field.scale == 0 || !std::isfinite(field.offset))
                    return Fail(fieldWhere + ": scale or offset is not usable");
            }
        } else {
            return Fail(fieldWhere + ": unsupported type '" + Quoted(type) + "'");
        }
        if (field.target == Target::Red || field.target == Target::Green || field.target == Target::Blue) {
            // Colour limits scale to 8 bits; without them, the prototype's range does.
            const char* channel = field.target == Target::Red ? "colorRed" : field.target == Target::Green ? "colorGreen" : "colorBlue";
            const pugi::xml_node lo = limits.child((std::string(channel) + "Minimum").c_str());
            const pugi::xml_node hi = limits.child((std::string(channel) + "Maximum").c_str());
            if (lo && hi) {
                field.colourMin = FloatText(lo), field.colourMax = FloatText(hi);
            } else if (field.encoding == Field::Encoding::Integer) {
                field.colourMin = double(field.minimum);
                field.colourMax = double(field.minimum) + std::ldexp(1.0, int(field.bits)) - 1;
                if (f.attribute("maximum")) field.colourMax = f.attribute("maximum").as_double();
            } else {
                field.colourMin = 0, field.colourMax = 1;  // float colour without limits: 0-1
            }
            if (!(field.colourMax > field.colourMin)) field.colourMax = field.colourMin + 1;
        }
        scan.fields.push_back(std::move(field));
    }
    if (scan.fields.empty()) return Fail(where + ": empty prototype");
    auto has = [&](Target t) { return std::any_of(scan.fields.begin(), scan.fields.end(), [t](const Field& f) { return f.target == t; }); };
    const bool cartesian = has(Target::X) && has(Target::Y) && has(Target::Z);
    const bool spherical = has(Target::Range) && has(Target::Azimuth) && has(Target::Elevation);
    if (!cartesian && !spherical) return Fail(where + ": neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation");
    if (cartesian && spherical)  // keep cartesian, decode spherical as discard
        for (auto& f : scan.fields)
            if (f.target == Target::Range || f.target == Target::Azimuth || f.target == Target::Elevation) f.target = Target::Discard;
    return scan;
}

// The columns one scan decodes into.
struct ScanColumns {
    PointCloud cloud;
    std::vector<std::uint8_t> channel[3];
    std::vector<std::uint8_t> invalid;  // 1 where an invalid state says so
    double localOrigin[3] = {0, 0, 0};
    bool originSet[3] = {false, false, false};
    bool spherical = false;
};

// Decodes as many whole values of `f` as its pending bytes hold (and the scan needs).
void DecodePending(Field& f, std::uint64_t recordCount, ScanColumns& c, std::vector<double>& batch) {
    batch.clear();
    const std::uint64_t wanted = recordCount - f.decoded;
    const std::uint64_t availableBits = std::uint64_t(f.pending.size()) * 8 - f.bitPos;
    if (f.encoding == Field::Encoding::Integer) {
        const unsigned w = f.bits;
        const std::uint64_t can = w == 0 ? wanted : std::min(wanted, availableBits / w);
        batch.resize(std::size_t(can));
        const std::uint64_t mask = w >= 64 ? ~0ull : ((1ull << w) - 1);
        // Eight zero bytes of slack let every value be read with one or two 8-byte loads.
        f.pending.insert(f.pending.end(), 16, 0);
        const std::uint8_t* p = f.pending.data();
        for (std::size_t i = 0; i < batch.size(); ++i) {
            std::uint64_t raw = 0;
            if (w > 0) {
                const std::uint64_t byte = f.bitPos >> 3;
                const unsigned shift = unsigned(f.bitPos & 7);
                raw = Load<std::uint64_t>(p + byte) >> shift;
                if (shift + w > 64) raw |= std::uint64_t(p[byte + 8]) << (64 - shift);
                raw &= mask;
                f.bitPos += w;
            }
            batch[i] = double(std::int64_t(std::uint64_t(f.minimum) + raw)) * f.scale + f.offset;
        }
        f.pending.resize(f.pending.size() - 16);
    } else {
        const std::size_t size = f.encoding == Field::Encoding::Float32 ? 4 : 8;
        const std::uint64_t can = std::min(wanted, availableBits / (8 * size));
        batch.resize(std::size_t(can));
        const std::uint8_t* p = f.pending.data() + (f.bitPos >> 3);
        if (size == 4) for (std::size_t i = 0; i < batch.size(); ++i) batch[i] = double(Load<float>(p + 4 * i));
        else for (std::size_t i = 0; i < batch.size(); ++i) batch[i] = Load<double>(p + 8 * i);
        f.bitPos += can * size * 8;
    }
    // Drop consumed whole bytes so that `pending` stays one packet long.
    const std::size_t consumed = std::size_t(f.bitPos >> 3);
    f.pending.erase(f.pending.begin(), f.pending.begin() + std::ptrdiff_t(consumed));
    f.bitPos -= std::uint64_t(consumed) * 8;

    const std::size_t start = std::size_t(f.decoded);
    f.decoded += batch.size();
    switch (f.target) {
        case Target::X: case Target::Y: case Target::Z: case Target::Range: case Target::Azimuth: case Target::Elevation: {
            const int a = f.target <= Target::Z ? int(f.target) : int(f.target) - int(Target::Range);
            std::vector<float>& col = a == 0 ? c.cloud.x : a == 1 ? c.cloud.y : c.cloud.z;
            // Cartesian values become float offsets from the scan's first value (rounded);
            // spherical ones stay raw until converted.
            if (!c.spherical && !c.originSet[a] && !batch.empty() && std::isfinite(batch[0]))
                c.localOrigin[a] = std::round(batch[0]), c.originSet[a] = true;
            const double shift = c.spherical ? 0.0 : c.localOrigin[a];
            for (std::size_t i = 0; i < batch.size(); ++i) col[start + i] = float(batch[i] - shift);
            break;
        }
        case Target::Red: case Target::Green: case Target::Blue: {
            auto& col = c.channel[int(f.target) - int(Target::Red)];
            const double k = 255.0 / (f.colourMax - f.colourMin);
            for (std::size_t i = 0; i < batch.size(); ++i) {
                const double v = (batch[i] - f.colourMin) * k;
                col[start + i] = std::uint8_t(std::clamp(std::isfinite(v) ? std::lround(v) : 0L, 0L, 255L));
            }
            break;
        }
        case Target::Intensity: {
            auto& col = c.cloud.attributes[0].As<float>();
            for (std::size_t i = 0; i < batch.size(); ++i) col[start + i] = float(batch[i]);
            break;
        }
        case Target::CartesianInvalid: case Target::SphericalInvalid:
            for (std::size_t i = 0; i < batch.size(); ++i)
                if (batch[i] == 2.0) c.invalid[start + i] = 1;
            break;
        case Target::Discard: break;
    }
}

Result<PointCloud> DecodeScan(const Pages& pages, Scan& scan, const std::string& where, std::vector<std::uint8_t>& packet,
                              std::size_t& droppedInvalid) {
    const auto sectionStart = pages.ToLogical(scan.fileOffset);
    std::uint8_t section[32];
    if (!sectionStart || !pages.Read(*sectionStart, 32, section))
        return Fail(where + ": points section offset " + Num(scan.fileOffset) + " is outside the file");
    if (section[0] != 1) return Fail(where + ": section at " + Num(scan.fileOffset) + " is not a CompressedVector (id " + Num(section[0]) + ")");
    const std::uint64_t sectionLength = Load<std::uint64_t>(section + 8);
    const std::uint64_t dataPhysical = Load<std::uint64_t>(section + 16);
    if (sectionLength > pages.LogicalSize() - *sectionStart)
        return Fail(where + ": section length " + Num(sectionLength) + " runs past the end of the file");
    const std::uint64_t sectionEnd = *sectionStart + sectionLength;
    const auto dataStart = pages.ToLogical(dataPhysical);
    if (scan.recordCount > 0 && (!dataStart || *dataStart < *sectionStart + 32 || *dataStart >= sectionEnd))
        return Fail(where + ": data offset " + Num(dataPhysical) + " lies outside its section");

    // Every record needs at least its bits: the count may not exceed what the section holds.
    std::uint64_t bitsPerRecord = 0;
    for (const auto& f : scan.fields)
        bitsPerRecord += f.encoding == Field::Encoding::Integer ? f.bits : f.encoding == Field::Encoding::Float32 ? 32 : 64;
    if (bitsPerRecord == 0) return Fail(where + ": records store no bits (every field is constant)");
    if (scan.recordCount > sectionLength * 8 / bitsPerRecord)
        return Fail(where + ": recordCount " + Num(scan.recordCount) + " cannot fit in a section of " + Num(sectionLength) + " bytes");

    ScanColumns c;
    const std::size_t n = std::size_t(scan.recordCount);
    c.spherical = std::none_of(scan.fields.begin(), scan.fields.end(), [](const Field& f) { return f.target == Target::X; });
    c.cloud.x.resize(n), c.cloud.y.resize(n), c.cloud.z.resize(n);
    bool colour = false, intensity = false, invalid = false;
    for (const auto& f : scan.fields) {
        colour |= f.target == Target::Red;
        intensity |= f.target == Target::Intensity;
        invalid |= f.target == Target::CartesianInvalid || f.target == Target::SphericalInvalid;
    }
    colour = colour && std::any_of(scan.fields.begin(), scan.fields.end(), [](const Field& f) { return f.target == Target::Green; }) &&
             std::any_of(scan.fields.begin(), scan.fields.end(), [](const Field& f) { return f.target == Target::Blue; });
    if (!colour)
        for (auto& f : scan.fields)
            if (f.target == Target::Red || f.target == Target::Green || f.target == Target::Blue) f.target = Target::Discard;
    if (colour) for (auto& ch : c.channel) ch.assign(n, 0);
    if (intensity) c.cloud.attributes.emplace_back("intensity", ScalarType::Float32, n);
    if (invalid) c.invalid.assign(n, 0);

    std::vector<double> batch;
    std::uint64_t at = scan.recordCount > 0 ? *dataStart : sectionEnd;
    auto done = [&] {
        return std::all_of(scan.fields.begin(), scan.fields.end(), [&](const Field& f) { return f.decoded == scan.recordCount; });
    };
    // Constant (0-bit) fields need no packet.
    for (auto& f : scan.fields)
        if (f.encoding == Field::Encoding::Integer && f.bits == 0) DecodePending(f, scan.recordCount, c, batch);
    while (!done()) {
        std::uint8_t head[4];
        if (at + 4 > sectionEnd || !pages.Read(at, 4, head))
            return Fail(where + ": section ends before all " + Num(scan.recordCount) + " records were decoded");
        const std::size_t length = std::size_t(Load<std::uint16_t>(head + 2)) + 1;
        if (at + length > sectionEnd) return Fail(where + ": packet at logical offset " + Num(at) + " runs past its section");
        if (head[0] == 1) {  // data packet
            packet.resize(length);
            if (!pages.Read(at, length, packet.data())) return Fail(where + ": packet runs past the end of the file");
            if (length < 6) return Fail(where + ": data packet of " + Num(length) + " bytes is too short");
            const std::size_t streams = Load<std::uint16_t>(packet.data() + 4);
            if (streams != scan.fields.size())
                return Fail(where + ": data packet has " + Num(streams) + " bytestreams for " + Num(scan.fields.size()) + " fields");
            std::size_t offset = 6 + 2 * streams;
            if (offset > length) return Fail(where + ": data packet header runs past the packet");
            for (std::size_t s = 0; s < streams; ++s) {
                const std::size_t bytes = Load<std::uint16_t>(packet.data() + 6 + 2 * s);
                if (offset + bytes > length) return Fail(where + ": bytestream " + Num(s) + " runs past its packet");
                Field& f = scan.fields[s];
                f.pending.insert(f.pending.end(), packet.begin() + std::ptrdiff_t(offset), packet.begin() + std::ptrdiff_t(offset + bytes));
                offset += bytes;
                if (f.decoded < scan.recordCount) DecodePending(f, scan.recordCount, c, batch);
            }
        } else if (head[0] != 0 && head[0] != 2) {  // 0: index packet, 2: empty packet
            return Fail(where + ": unknown packet type " + Num(head[0]) + " at logical offset " + Num(at));
        }
        at += length;
    }

    PointCloud& cloud = c.cloud;
    if (c.spherical) {
        // x, y, z hold range, azimuth, elevation (radians) until here.
        for (std::size_t i = 0; i < n; ++i) {
            const double r = cloud.x[i], az = cloud.y[i], el = cloud.z[i];
            cloud.x[i] = float(r * std::cos(el) * std::cos(az));
            cloud.y[i] = float(r * std::cos(el) * std::sin(az));
            cloud.z[i] = float(r * std::sin(el));
        }
    }
    if (colour) {
        cloud.rgba.resize(n);
        for (std::size_t i = 0; i < n; ++i) cloud.rgba[i] = PackRgb(c.channel[0][i], c.channel[1][i], c.channel[2][i]);
        for (auto& ch : c.channel) ch = {};
    }
    // Pose: world = R (local origin + p) + t; the origin takes the double part.
    const Eigen::Matrix3d r = scan.rotation.toRotationMatrix();
    const Eigen::Vector3d local(c.localOrigin[0], c.localOrigin[1], c.localOrigin[2]);
    cloud.origin = r * local + scan.translation;
    if (!r.isIdentity(0)) {
        const Eigen::Matrix3f rf = r.cast<float>();
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector3f p = rf * cloud.Local(i);
            cloud.x[i] = p.x(), cloud.y[i] = p.y(), cloud.z[i] = p.z();
        }
    }
    if (invalid) {
        std::size_t out = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (c.invalid[i]) continue;
            cloud.x[out] = cloud.x[i], cloud.y[out] = cloud.y[i], cloud.z[out] = cloud.z[i];
            if (colour) cloud.rgba[out] = cloud.rgba[i];
            if (intensity) cloud.attributes[0].As<float>()[out] = cloud.attributes[0].As<float>()[i];
            ++out;
        }
        droppedInvalid += n - out;
        cloud.Resize(out);
    }
    return std::move(cloud);
}

}  // namespace

std::uint32_t Crc32c(std::span<const std::uint8_t> bytes) {
#if defined(__x86_64__)
    if (__builtin_cpu_supports("sse4.2")) return Crc32cHardware(bytes.data(), bytes.size());
#endif
    boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true> crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
}

Result<PointCloud> DecodeE57(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), "ASTM-E57", 8) != 0)
        return Fail(name + ": not an E57 file (no ASTM-E57 signature)");
    const std::uint8_t* h = bytes.data();
    const std::uint32_t major = Load<std::uint32_t>(h + 8);
    const std::uint64_t physicalLength = Load<std::uint64_t>(h + 16);
    const std::uint64_t xmlOffset = Load<std::uint64_t>(h + 24);
    const std::uint64_t xmlLength = Load<std::uint64_t>(h + 32);
    const std::uint64_t pageSize = Load<std::uint64_t>(h + 40);
    if (major != 1) return Fail(name + ": unsupported E57 version " + Num(major));
    if (pageSize < 64 || pageSize > (1u << 20) || !std::has_single_bit(pageSize))
        return Fail(name + ": page size " + Num(pageSize) + " is not a power of two in 64..1048576");
    if (physicalLength != bytes.size())
        return Fail(name + ": header says the file has " + Num(physicalLength) + " bytes, it has " + Num(bytes.size()));
    if (physicalLength % pageSize != 0)
        return Fail(name + ": file length " + Num(physicalLength) + " is not a whole number of " + Num(pageSize) + "-byte pages");

    // Every page ends in the big-endian CRC-32C of the rest of the page.
    const std::size_t pageCount = std::size_t(physicalLength / pageSize);
    for (std::size_t page = 0; page < pageCount; ++page) {
        const std::uint8_t* p = h + page * pageSize;
        const std::uint32_t computed = Crc32c({p, std::size_t(pageSize) - kCrcBytes});
        const std::uint8_t* s = p + pageSize - kCrcBytes;
        const std::uint32_t stored = (std::uint32_t(s[0]) << 24) | (std::uint32_t(s[1]) << 16) | (std::uint32_t(s[2]) << 8) | s[3];
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // fuzzers mutate bytes without fixing CRCs
        if (computed != stored) {
            char buf[96];
            std::snprintf(buf, sizeof buf, ": page %zu fails its CRC check (stored %08x, computed %08x)", page, stored, computed);
            return Fail(name + buf);
        }
#else
        (void)computed, (void)stored;
#endif
        if ((page & 0x3FFF) == 0) ReportProgress(options.progress, "checking " + name, double(page) / double(pageCount));
    }

    const Pages pages(bytes, std::size_t(pageSize));
    const auto xmlStart = pages.ToLogical(xmlOffset);
    if (!xmlStart || xmlLength > pages.LogicalSize() || *xmlStart > pages.LogicalSize() - xmlLength)
        return Fail(name + ": XML section (offset " + Num(xmlOffset) + ", " + Num(xmlLength) + " bytes) lies outside the file");
    std::vector<std::uint8_t> xml(static_cast<std::size_t>(xmlLength));
    pages.Read(*xmlStart, xml.size(), xml.data());

    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed)
        return Fail(name + ": XML section: " + parsed.description() + " at byte " + Num(std::uint64_t(std::max<std::ptrdiff_t>(0, parsed.offset))));
    const pugi::xml_node root = doc.child("e57Root");
    if (!root) return Fail(name + ": XML section has no e57Root");

    PointCloud merged;
    std::vector<std::uint8_t> packet;
    std::size_t droppedInvalid = 0, index = 0, total = 0;
    const pugi::xml_node data3D = root.child("data3D");
    const std::size_t scans = std::size_t(std::distance(data3D.children("vectorChild").begin(), data3D.children("vectorChild").end()));
    for (const pugi::xml_node& child : data3D.children("vectorChild")) {
        auto scan = ParseScan(child, index, name);
        if (!scan) return Fail(scan.error());
        const std::string where = name + ": scan " + Num(index + 1) + (scan->name.empty() ? "" : " (" + Quoted(scan->name) + ")");
        auto cloud = DecodeScan(pages, *scan, where, packet, droppedInvalid);
        if (!cloud) return Fail(cloud.error());
        total += cloud->Size();
        if (index == 0) merged = std::move(*cloud);
        else merged.Append(*cloud);
        ++index;
        ReportProgress(options.progress, "reading " + name, double(index) / double(scans));
    }
    if (index == 0 && options.warn) options.warn(name + ": no data3D scans");
    if (droppedInvalid > 0 && options.warn)
        options.warn(name + ": " + Num(droppedInvalid) + " points with an invalid state dropped");
    if (const char* crs = root.child("coordinateMetadata").child_value(); *crs) merged.crs.wkt = crs;
    (void)total;
    return merged;
}

Result<PointCloud> ReadE57(const std::filesystem::path& path, const ReadOptions& options) {
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    return DecodeE57(AsUnsigned(file->Bytes()), path.string(), options);
}

}  // namespace lucent::io
