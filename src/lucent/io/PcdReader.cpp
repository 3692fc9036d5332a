#include "lucent/io/PcdReader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <vector>

#include <lzf.h>

#include "lucent/io/ByteReader.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/TextScanner.h"

namespace lucent::io {
namespace {

std::string Num(std::uint64_t v) { return std::to_string(v); }

// Where a field's values go.
enum class Target { X, Y, Z, NormalX, NormalY, NormalZ, PackedRgb, Red, Green, Blue, Attribute, Skip };

// The C++ type of a PCD field: TYPE letter and SIZE.
enum class Kind { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct Field {
    std::string name;
    char type = 'F';
    std::size_t size = 4, count = 1;
    std::size_t offset = 0;  // in a binary record; for binary_compressed, per-point offset of its block
    Kind kind = Kind::Float32;
    Target target = Target::Skip;
    std::size_t attribute = 0;  // index into cloud.attributes when target == Attribute
};

std::optional<Kind> KindOf(char type, std::size_t size) {
    switch (type) {
        case 'I': return size == 1 ? Kind::Int8 : size == 2 ? Kind::Int16 : size == 4 ? Kind::Int32 : size == 8 ? std::optional(Kind::Int64) : std::nullopt;
        case 'U': return size == 1 ? Kind::UInt8 : size == 2 ? Kind::UInt16 : size == 4 ? Kind::UInt32 : size == 8 ? std::optional(Kind::UInt64) : std::nullopt;
        case 'F': return size == 4 ? Kind::Float32 : size == 8 ? std::optional(Kind::Float64) : std::nullopt;
        default: return std::nullopt;
    }
}

ScalarType AttributeType(Kind k) {
    switch (k) {
        case Kind::Int8: return ScalarType::Int8;
        case Kind::UInt8: return ScalarType::UInt8;
        case Kind::Int16: return ScalarType::Int16;
        case Kind::UInt16: return ScalarType::UInt16;
        case Kind::Int32: return ScalarType::Int32;
        case Kind::UInt32: return ScalarType::UInt32;
        case Kind::Float32: return ScalarType::Float32;
        default: return ScalarType::Float64;  // 64-bit integers widen to double
    }
}

// Calls f(T{}) with the field's C++ type.
template <class F>
void WithType(Kind k, F&& f) {
    switch (k) {
        case Kind::Int8: return f(std::int8_t{});
        case Kind::UInt8: return f(std::uint8_t{});
        case Kind::Int16: return f(std::int16_t{});
        case Kind::UInt16: return f(std::uint16_t{});
        case Kind::Int32: return f(std::int32_t{});
        case Kind::UInt32: return f(std::uint32_t{});
        case Kind::Int64: return f(std::int64_t{});
        case Kind::UInt64: return f(std::uint64_t{});
        case Kind::Float32: return f(float{});
        case Kind::Float64: return f(double{});
    }
}

// "GpsTime" -> "gps_time", "Intensity" -> "intensity", "normal_x" unchanged.
std::string SnakeCase(std::string_view name) {
    std::string out;
    for (std::size_t i = 0; i < name.size(); ++i) {
        const char c = name[i];
        if (std::isupper(static_cast<unsigned char>(c)) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1])))
            out += '_';
        out += char(std::tolower(static_cast<unsigned char>(c)));
    }
    return out;
}

Target TargetOf(std::string_view snake) {
    if (snake == "x") return Target::X;
    if (snake == "y") return Target::Y;
    if (snake == "z") return Target::Z;
    if (snake == "normal_x" || snake == "nx") return Target::NormalX;
    if (snake == "normal_y" || snake == "ny") return Target::NormalY;
    if (snake == "normal_z" || snake == "nz") return Target::NormalZ;
    if (snake == "rgb" || snake == "rgba") return Target::PackedRgb;
    if (snake == "r" || snake == "red") return Target::Red;
    if (snake == "g" || snake == "green") return Target::Green;
    if (snake == "b" || snake == "blue") return Target::Blue;
    if (snake == "_") return Target::Skip;
    return Target::Attribute;
}

struct Header {
    std::vector<Field> fields;
    std::size_t recordSize = 0;
    std::uint64_t points = 0;
    bool organized = false;      // HEIGHT > 1: rows of a depth camera's image
    std::string data;
    bool doublePositions = false;
    bool channelColour = false;  // separate r, g, b fields
};

Result<Header> ParseHeader(TextScanner& text, const std::string& name, const ReadOptions& options) {
    Header h;
    std::vector<std::string_view> names, sizes, types, counts;
    std::uint64_t width = 0, height = 1;
    bool havePoints = false, haveWidth = false;
    std::string_view line;
    std::string_view tokens[512];
    auto list = [&](std::string_view l, std::vector<std::string_view>& out) {
        const std::size_t k = SplitFields(l, tokens, 512);
        out.assign(tokens + 1, tokens + std::min<std::size_t>(k, 512));
        return k <= 512;
    };
    while (text.NextLine(line)) {
        const std::string where = name + ":" + Num(text.LineNumber());
        if (text.LineNumber() > 1000) return Fail(name + ": no DATA line in the first 1000 lines; not a PCD file");
        line = Trim(line);
        if (line.empty() || line[0] == '#') continue;
        std::string_view key = line.substr(0, line.find_first_of(" \t"));
        if (key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT") {
            auto& out = key == "FIELDS" ? names : key == "SIZE" ? sizes : key == "TYPE" ? types : counts;
            if (!list(line, out)) return Fail(where + ": more than 511 fields");
        } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
            std::string_view f[3];
            std::uint64_t v = 0;
            if (SplitFields(line, f, 3) != 2 || !ParseNumber(f[1], v))
                return Fail(where + ": " + std::string(key) + " needs one whole number");
            if (key == "WIDTH") width = v, haveWidth = true;
            else if (key == "HEIGHT") height = v;
            else h.points = v, havePoints = true;
        } else if (key == "DATA") {
            std::string_view f[3];
            if (SplitFields(line, f, 3) != 2) return Fail(where + ": DATA needs one of ascii, binary, binary_compressed");
            h.data = std::string(f[1]);
            break;
        } else if (key != "VERSION" && key != "VIEWPOINT") {
            if (options.warn) options.warn(where + ": unknown header line '" + std::string(key) + "' ignored");
        }
    }
    h.organized = height > 1;
    if (h.data.empty()) return Fail(name + ": no DATA line in the PCD header");
    if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
        return Fail(name + ": unknown DATA encoding '" + h.data + "'");
    if (names.empty()) return Fail(name + ": no FIELDS line in the PCD header");
    if (counts.empty()) counts.assign(names.size(), "1");
    if (sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size())
        return Fail(name + ": FIELDS lists " + Num(names.size()) + " fields but SIZE " + Num(sizes.size()) + ", TYPE " +
                    Num(types.size()) + ", COUNT " + Num(counts.size()));
    if (!havePoints) {
        if (!haveWidth) return Fail(name + ": neither POINTS nor WIDTH in the PCD header");
        h.points = width * height;
    } else if (haveWidth && width * height != h.points && options.warn) {
        options.warn(name + ": POINTS " + Num(h.points) + " differs from WIDTH x HEIGHT = " + Num(width * height) + "; using POINTS");
    }
    bool seen[3] = {false, false, false};
    int colourChannels = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
        Field f;
        f.name = std::string(names[i]);
        std::uint64_t size = 0, count = 0;
        if (!ParseNumber(sizes[i], size) || !ParseNumber(counts[i], count) || types[i].size() != 1 || count == 0 || count > 65536)
            return Fail(name + ": field '" + f.name + "' has SIZE " + std::string(sizes[i]) + ", TYPE " + std::string(types[i]) +
                        ", COUNT " + std::string(counts[i]));
        f.type = types[i][0], f.size = std::size_t(size), f.count = std::size_t(count);
        const auto kind = KindOf(f.type, f.size);
        if (!kind) return Fail(name + ": field '" + f.name + "' has TYPE " + std::string(1, f.type) + " with SIZE " + Num(size));
        f.kind = *kind;
        f.offset = h.recordSize;
        h.recordSize += f.size * f.count;
        const std::string snake = SnakeCase(f.name);
        f.target = f.count == 1 ? TargetOf(snake) : Target::Skip;
        if (f.count > 1 && snake != "_" && options.warn)
            options.warn(name + ": field '" + f.name + "' has " + Num(f.count) + " values per point; skipped");
        const int axis = f.target == Target::X ? 0 : f.target == Target::Y ? 1 : f.target == Target::Z ? 2 : -1;
        if (axis >= 0) {
            seen[axis] = true;
            if (f.kind == Kind::Float64) h.doublePositions = true;
        }
        if (f.target == Target::Red || f.target == Target::Green || f.target == Target::Blue) ++colourChannels;
        if (f.target == Target::Attribute) f.name = snake;
        h.fields.push_back(std::move(f));
    }
    if (!seen[0] || !seen[1] || !seen[2]) return Fail(name + ": PCD has no x, y and z fields");
    h.channelColour = colourChannels == 3;
    if (!h.channelColour)  // r without g and b: keep as attributes
        for (auto& f : h.fields)
            if (f.target == Target::Red || f.target == Target::Green || f.target == Target::Blue)
                f.target = Target::Attribute, f.name = SnakeCase(f.name);
    return h;
}

// Destination columns, sized for every point of the file before NaN removal.
struct Sinks {
    float* position[3] = {};
    float* normal[3] = {};
    std::uint32_t* rgba = nullptr;
    std::vector<std::uint16_t> channels[3];  // separate r, g, b, merged into rgba at the end
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

// Decodes rows [begin, end) of one field whose i-th value sits at base + i * stride.
void DecodeField(const Field& f, const std::uint8_t* base, std::size_t stride, std::size_t begin, std::size_t end,
                 Sinks& s, PointCloud& cloud) {
    WithType(f.kind, [&](auto zero) {
        using T = decltype(zero);
        switch (f.target) {
            case Target::X: case Target::Y: case Target::Z: {
                const int a = int(f.target) - int(Target::X);
                float* dst = s.position[a];
                const double shift = s.origin[a];
                for (std::size_t i = begin; i < end; ++i) dst[i] = float(double(Load<T>(base + i * stride)) - shift);
                break;
            }
            case Target::NormalX: case Target::NormalY: case Target::NormalZ: {
                float* dst = s.normal[int(f.target) - int(Target::NormalX)];
                for (std::size_t i = begin; i < end; ++i) dst[i] = float(Load<T>(base + i * stride));
                break;
            }
            case Target::PackedRgb:
                if (f.size == 4)
                    for (std::size_t i = begin; i < end; ++i) {
                        const std::uint32_t v = Load<std::uint32_t>(base + i * stride);  // 0x00RRGGBB, as float bits or not
                        s.rgba[i] = PackRgb(std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v));
                    }
                break;
            case Target::Red: case Target::Green: case Target::Blue: {
                std::uint16_t* dst = s.channels[int(f.target) - int(Target::Red)].data();
                for (std::size_t i = begin; i < end; ++i) {
                    const double v = double(Load<T>(base + i * stride));
                    dst[i] = std::uint16_t(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 65535.0));
                }
                break;
            }
            case Target::Attribute: {
                Attribute& a = cloud.attributes[f.attribute];
                if constexpr (sizeof(T) == 8 && !std::is_floating_point_v<T>) {
                    auto& dst = a.As<double>();
                    for (std::size_t i = begin; i < end; ++i) dst[i] = double(Load<T>(base + i * stride));
                } else {
                    auto& dst = a.As<T>();
                    for (std::size_t i = begin; i < end; ++i) dst[i] = Load<T>(base + i * stride);
                }
                break;
            }
            case Target::Skip: break;
        }
    });
}

// Parses one ASCII value of field f into row i.
bool ParseField(const Field& f, std::string_view token, std::size_t i, Sinks& s, PointCloud& cloud) {
    switch (f.target) {
        case Target::X: case Target::Y: case Target::Z: {
            double v;
            if (!ParseNumber(token, v)) return false;
            const int a = int(f.target) - int(Target::X);
            s.position[a][i] = float(v - s.origin[a]);
            return true;
        }
        case Target::PackedRgb: {
            std::uint32_t bits;
            if (f.type == 'F') {
                float v;
                if (!ParseNumber(token, v)) return false;
                std::memcpy(&bits, &v, 4);
            } else if (!ParseNumber(token, bits)) {
                return false;
            }
            s.rgba[i] = PackRgb(std::uint8_t(bits >> 16), std::uint8_t(bits >> 8), std::uint8_t(bits));
            return true;
        }
        default: {
            double v;
            if (!ParseNumber(token, v)) return false;
            if (f.target == Target::NormalX || f.target == Target::NormalY || f.target == Target::NormalZ)
                s.normal[int(f.target) - int(Target::NormalX)][i] = float(v);
            else if (f.target == Target::Red || f.target == Target::Green || f.target == Target::Blue)
                s.channels[int(f.target) - int(Target::Red)][i] = std::uint16_t(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 65535.0));
            else if (f.target == Target::Attribute)
                cloud.attributes[f.attribute].Set(i, v);
            return true;
        }
    }
}

// Drops points with a non-finite coordinate from every column; returns how many.
std::size_t DropNonFinite(PointCloud& cloud) {
    const std::size_t n = cloud.Size();
    std::size_t out = 0;
    std::vector<std::uint8_t> keep(n);
    for (std::size_t i = 0; i < n; ++i)
        keep[i] = std::isfinite(cloud.x[i]) && std::isfinite(cloud.y[i]) && std::isfinite(cloud.z[i]);
    const std::size_t kept = std::size_t(std::count(keep.begin(), keep.end(), 1));
    if (kept == n) return 0;
    auto compact = [&](auto& v) {
        if (v.empty()) return;
        out = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (keep[i]) v[out++] = v[i];
        v.resize(out);
    };
    compact(cloud.x), compact(cloud.y), compact(cloud.z), compact(cloud.rgba);
    compact(cloud.nx), compact(cloud.ny), compact(cloud.nz);
    for (auto& a : cloud.attributes) std::visit(compact, a.values);
    return n - kept;
}

}  // namespace

Result<PointCloud> DecodePcd(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    TextScanner text(bytes);
    auto parsed = ParseHeader(text, name, options);
    if (!parsed) return Fail(parsed.error());
    Header& h = *parsed;
    const std::size_t dataStart = text.Offset();
    const std::uint8_t* data = bytes.data() + dataStart;
    const std::size_t dataBytes = bytes.size() - dataStart;

    // How many points the bytes can hold: the header's count is never trusted for allocation.
    std::uint64_t n = h.points;
    std::vector<std::uint8_t> decompressed;
    if (h.data == "binary") {
        const std::uint64_t available = h.recordSize ? dataBytes / h.recordSize : 0;
        if (n > available)
            return Fail(name + ": header promises " + Num(n) + " points of " + Num(h.recordSize) + " bytes, file holds " + Num(available));
    } else if (h.data == "binary_compressed") {
        if (dataBytes < 8) return Fail(name + ": binary_compressed block has no size words");
        const std::uint32_t compressedSize = Load<std::uint32_t>(data), rawSize = Load<std::uint32_t>(data + 4);
        if (compressedSize > dataBytes - 8)
            return Fail(name + ": compressed block of " + Num(compressedSize) + " bytes runs past the end of the file (" +
                        Num(dataBytes - 8) + " bytes left)");
        if (n > 0xFFFFFFFFull || std::uint64_t(rawSize) != n * h.recordSize)
            return Fail(name + ": uncompressed size " + Num(rawSize) + " does not match " + Num(n) + " points of " + Num(h.recordSize) + " bytes");
        // LZF expands at most ~100 times (a 3-byte back reference copies 264 bytes), so a
        // larger claim is a lie we must not allocate for.
        if (rawSize > 100ull * compressedSize + 1024)
            return Fail(name + ": uncompressed size " + Num(rawSize) + " is impossible for " + Num(compressedSize) + " bytes of LZF");
        decompressed.resize(rawSize);
        if (rawSize > 0) {
            const unsigned got = lzf_decompress(data + 8, compressedSize, decompressed.data(), rawSize);
            if (got != rawSize) return Fail(name + ": corrupt LZF data (" + Num(got) + " of " + Num(rawSize) + " bytes decoded)");
        }
    } else {
        // ascii: every value takes at least two bytes ("0 "), so a line at least two per
        // value; reserve no more rows than the bytes can hold, whatever POINTS says.
        std::uint64_t values = 0;
        for (const auto& f : h.fields) values += f.count;
        n = std::min<std::uint64_t>(n, dataBytes / (2 * std::max<std::uint64_t>(1, values)) + 1);
    }

    PointCloud cloud;
    cloud.depthCameraImage = h.organized;
    Sinks s;
    // Float64 positions: the first finite point, rounded, becomes the origin.
    if (h.doublePositions && h.data != "ascii" && n > 0) {
        for (const Field& f : h.fields) {
            const int a = f.target == Target::X ? 0 : f.target == Target::Y ? 1 : f.target == Target::Z ? 2 : -1;
            if (a < 0) continue;
            const std::uint8_t* p = h.data == "binary" ? data + f.offset : decompressed.data() + n * f.offset;
            const std::size_t stride = h.data == "binary" ? h.recordSize : f.size;
            for (std::uint64_t i = 0; i < n; ++i) {
                double v = 0;
                WithType(f.kind, [&](auto zero) { v = double(Load<decltype(zero)>(p + i * stride)); });
                if (std::isfinite(v)) {
                    s.origin[a] = std::round(v);
                    break;
                }
            }
        }
    }
    cloud.origin = s.origin;
    const std::size_t count = std::size_t(n);
    cloud.Resize(count);
    for (int a = 0; a < 3; ++a) s.position[a] = (a == 0 ? cloud.x : a == 1 ? cloud.y : cloud.z).data();
    bool normals = false;
    for (auto& f : h.fields) {
        if (f.target == Target::NormalX || f.target == Target::NormalY || f.target == Target::NormalZ) normals = true;
        if (f.target == Target::PackedRgb && f.size != 4) {
            f.target = Target::Attribute, f.name = SnakeCase(f.name);
        }
        if (f.target == Target::PackedRgb) cloud.rgba.assign(count, PackRgb(128, 128, 128));
        if (f.target == Target::Attribute) {
            if (cloud.FindAttribute(f.name)) {
                f.target = Target::Skip;
                if (options.warn) options.warn(name + ": field '" + f.name + "' appears twice; the second is skipped");
                continue;
            }
            f.attribute = cloud.attributes.size();
            cloud.attributes.emplace_back(f.name, AttributeType(f.kind), count);
        }
    }
    if (normals) {
        cloud.nx.assign(count, 0.f), cloud.ny.assign(count, 0.f), cloud.nz.assign(count, 0.f);
        s.normal[0] = cloud.nx.data(), s.normal[1] = cloud.ny.data(), s.normal[2] = cloud.nz.data();
    }
    s.rgba = cloud.rgba.empty() ? nullptr : cloud.rgba.data();
    if (h.channelColour)
        for (auto& c : s.channels) c.assign(count, 0);

    if (h.data == "ascii") {
        std::size_t valuesPerLine = 0;
        for (const auto& f : h.fields) valuesPerLine += f.count;
        std::vector<std::string_view> tokens(valuesPerLine + 1);
        std::string_view line;
        // Text does not say how precise it is: the first point, rounded, is the origin.
        for (TextScanner ahead = text; ahead.NextLine(line);) {
            if (SplitFields(line, tokens.data(), tokens.size()) != valuesPerLine) continue;
            std::size_t t = 0;
            for (const auto& f : h.fields) {
                const int a = f.target == Target::X ? 0 : f.target == Target::Y ? 1 : f.target == Target::Z ? 2 : -1;
                double v = 0;
                if (a >= 0 && ParseNumber(tokens[t], v) && std::isfinite(v)) s.origin[a] = std::round(v);
                t += f.count;
            }
            break;
        }
        cloud.origin = s.origin;
        std::size_t row = 0;
        while (row < count && text.NextLine(line)) {
            const std::size_t k = SplitFields(line, tokens.data(), tokens.size());
            if (k == 0) continue;
            const std::string where = name + ":" + Num(text.LineNumber());
            if (k != valuesPerLine) return Fail(where + ": expected " + Num(valuesPerLine) + " values, got " + Num(k));
            std::size_t t = 0;
            for (const auto& f : h.fields) {
                if (f.target != Target::Skip && !ParseField(f, tokens[t], row, s, cloud))
                    return Fail(where + ": '" + std::string(tokens[t].substr(0, 40)) + "' is not a number");
                t += f.count;
            }
            ++row;
            if ((row & 0xFFFF) == 0) ReportProgress(options.progress, "reading " + name, double(text.Offset()) / double(text.Size()));
        }
        if (row < h.points && options.warn)
            options.warn(name + ": header promises " + Num(h.points) + " points, file holds " + Num(row) + "; using " + Num(row));
        if (row < count) {
            cloud.Resize(row);
            for (auto& c : s.channels)
                if (!c.empty()) c.resize(row);
        }
    } else {
        const bool packed = h.data == "binary";
        constexpr std::size_t kSlice = 1 << 15;
        const std::int64_t slices = std::int64_t((count + kSlice - 1) / kSlice);
        // Each slice decodes every field for its rows: the rows stay in cache across fields.
#pragma omp parallel for schedule(static)
        for (std::int64_t sl = 0; sl < slices; ++sl) {
            const std::size_t begin = std::size_t(sl) * kSlice, end = std::min(count, begin + kSlice);
            for (const Field& f : h.fields) {
                if (f.target == Target::Skip) continue;
                const std::uint8_t* base = packed ? data + f.offset : decompressed.data() + count * f.offset;
                DecodeField(f, base, packed ? h.recordSize : f.size * f.count, begin, end, s, cloud);
            }
        }
        ReportProgress(options.progress, "reading " + name, 1.0);
    }

    if (h.channelColour) {
        const std::size_t m = cloud.Size();
        std::uint16_t maxValue = 0;
        for (const auto& c : s.channels)
            for (std::size_t i = 0; i < m; ++i) maxValue = std::max(maxValue, c[i]);
        const int shift = maxValue > 255 ? 8 : 0;
        cloud.rgba.resize(m);
        for (std::size_t i = 0; i < m; ++i)
            cloud.rgba[i] = PackRgb(std::uint8_t(s.channels[0][i] >> shift), std::uint8_t(s.channels[1][i] >> shift),
                                    std::uint8_t(s.channels[2][i] >> shift));
    }
    if (const std::size_t dropped = DropNonFinite(cloud); dropped > 0 && options.warn)
        options.warn(name + ": " + Num(dropped) + " points with NaN or infinite coordinates dropped");
    return cloud;
}

Result<PointCloud> ReadPcd(const std::filesystem::path& path, const ReadOptions& options) {
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    return DecodePcd(AsUnsigned(file->Bytes()), path.string(), options);
}

}  // namespace lucent::io
