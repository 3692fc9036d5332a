#include "lucent/io/SpbrReader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "lucent/io/AtomicFile.h"
#include "lucent/io/ByteReader.h"
#include "lucent/io/ByteSource.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/TextScanner.h"

namespace lucent::io {
namespace {

constexpr std::size_t kRecordBytes = 27;  // 6 float32 + 3 uint8

std::string Num(std::uint64_t v) { return std::to_string(v); }

// SPBR's directives that only the original viewer used: accepted and ignored quietly.
constexpr std::string_view kViewerOnly[] = {"#/PointSize", "#/WireframeBox", "#/FPS", "#/LOD", "#/ParticleZoom",
                                            "#/CameraFar", "#/Shuffle", "#/ForcedShuffle", "#/MouseRotSpeed",
                                            "#/MouseZoomSpeed", "#/BoundingBox", "#/StandardBoundingBox"};

class HeaderParser {
public:
    HeaderParser(const std::string& name, const ReadOptions& options, SpbrSettings& s) : name_(name), options_(options), s_(s) {}

    // Applies one "#/..." line; `line` is its number.
    Result<void> Apply(std::string_view text, std::size_t line) {
        std::string_view f[16];
        const std::size_t k = SplitFields(text, f, 16);
        const std::string_view key = f[0];
        where_ = name_ + ":" + Num(line) + ": " + std::string(key);
        double v[15] = {};
        const std::size_t args = std::min<std::size_t>(k, 16) - 1;
        for (std::size_t i = 0; i < args; ++i)
            if (!ParseNumber(f[i + 1], v[i]) || !std::isfinite(v[i]))
                return Fail(where_ + ": '" + std::string(f[i + 1].substr(0, 40)) + "' is not a number");
        auto need = [&](std::size_t n) -> Result<void> {
            if (args < n) return Fail(where_ + " needs " + Num(n) + " number" + (n > 1 ? "s" : "") + ", got " + Num(args));
            return {};
        };
        auto byte = [](double x) { return std::uint8_t(std::clamp(std::lround(x), 0L, 255L)); };
        if (key == "#/SPBR_ASCII_Data" || key == "#/SPBR_Binary_Data" || key == "#/EndHeader") return {};
        if (key == "#/RepeatLevel" || key == "#/ImageResolution") {
            LUCENT_TRY(need(1));
            if (v[0] < 1 || v[0] > 1e6) return Fail(where_ + ": " + std::string(f[1]) + " is outside 1..1000000");
            (key == "#/RepeatLevel" ? s_.repeatLevel : s_.imageResolutionPx) = int(v[0]);
        } else if (key == "#/BGColorRGBByte" || key == "#/ColorRGBByte") {
            LUCENT_TRY(need(3));
            (key == "#/BGColorRGBByte" ? s_.background : s_.forcedColour) = SpbrSettings::Rgb{byte(v[0]), byte(v[1]), byte(v[2])};
        } else if (key == "#/ColorRGB") {
            LUCENT_TRY(need(3));
            s_.forcedColour = SpbrSettings::Rgb{byte(v[0] * 255), byte(v[1] * 255), byte(v[2] * 255)};
        } else if (key == "#/Shading") {
            LUCENT_TRY(need(1));
            s_.shading = v[0] != 0;
        } else if (key == "#/LambertShading") {
            LUCENT_TRY(need(2));
            s_.lambert = SpbrSettings::Lambert{float(v[0]), float(v[1])};
        } else if (key == "#/PhongShading") {
            LUCENT_TRY(need(4));
            s_.phong = SpbrSettings::Phong{float(v[0]), float(v[1]), float(v[2]), float(v[3])};
        } else if (key == "#/CameraPosition" || key == "#/LookAt" || key == "#/Origin") {
            LUCENT_TRY(need(3));
            auto& target = key == "#/CameraPosition" ? s_.cameraPosition : key == "#/LookAt" ? s_.lookAt : s_.origin;
            target = Eigen::Vector3d(v[0], v[1], v[2]);
        } else if (key == "#/BaseVector") {
            LUCENT_TRY(need(6));
            const Eigen::Vector3d e1(v[0], v[1], v[2]), e2(v[3], v[4], v[5]);
            if (e1.cross(e2).norm() < 1e-12) return Fail(where_ + ": the two vectors are parallel or zero");
            s_.baseVectors = std::array<Eigen::Vector3d, 2>{e1, e2};
        } else if (key == "#/ViewAngle" || key == "#/CameraZoom") {
            LUCENT_TRY(need(1));
            (key == "#/ViewAngle" ? s_.viewAngleDeg : s_.cameraZoom) = v[0];
        } else if (key == "#/OrthogonalCamera" || key == "#/PerspectiveCamera") {
            s_.orthographic = key == "#/OrthogonalCamera";
        } else if (key == "#/ReverseNormals") {
            LUCENT_TRY(need(1));
            s_.reverseNormals = v[0] != 0;
        } else if (key == "#/NumParticles") {
            LUCENT_TRY(need(1));
            if (v[0] < 0) return Fail(where_ + ": negative count");
            s_.numParticles = std::uint64_t(std::min(v[0], 1e19));
        } else if (std::find(std::begin(kViewerOnly), std::end(kViewerOnly), key) != std::end(kViewerOnly)) {
            if (options_.warn) options_.warn(where_ + " is for SPBR's viewer; ignored");
        } else if (options_.warn) {
            options_.warn(where_ + ": unknown directive; ignored");
        }
        return {};
    }

private:
    const std::string& name_;
    const ReadOptions& options_;
    SpbrSettings& s_;
    std::string where_;
};

// Applies #/Origin, #/BaseVector and #/ReverseNormals once the points are in.
void ApplyFrame(SpbrFile& file) {
    PointCloud& c = file.cloud;
    const SpbrSettings& s = file.settings;
    if (s.baseVectors) {
        Eigen::Matrix3d m;
        m.col(0) = (*s.baseVectors)[0], m.col(1) = (*s.baseVectors)[1], m.col(2) = m.col(0).cross(m.col(1));
        const Eigen::Matrix3f mf = m.cast<float>();
        for (std::size_t i = 0; i < c.Size(); ++i) {
            const Eigen::Vector3f p = mf * c.Local(i);
            c.x[i] = p.x(), c.y[i] = p.y(), c.z[i] = p.z();
        }
        // Normals turn with the frame (and are renormalised: the vectors need not be unit).
        for (std::size_t i = 0; i < c.nx.size(); ++i) {
            Eigen::Vector3f n = mf * Eigen::Vector3f(c.nx[i], c.ny[i], c.nz[i]);
            if (n.squaredNorm() > 0) n.normalize();
            c.nx[i] = n.x(), c.ny[i] = n.y(), c.nz[i] = n.z();
        }
        c.origin = m * c.origin;
    }
    if (s.origin) c.origin += *s.origin;
    if (s.reverseNormals)
        for (std::size_t i = 0; i < c.nx.size(); ++i) c.nx[i] = -c.nx[i], c.ny[i] = -c.ny[i], c.nz[i] = -c.nz[i];
}

void Warn(const ReadOptions& options, const std::string& message) {
    if (options.warn) options.warn(message);
}

}  // namespace

namespace {

// `bytes` holds the file, or for a binary file read through `source` at least its header
// (then the records come from `source`, which reads the whole file).
Result<SpbrFile> Decode(std::span<const std::uint8_t> bytes, ByteSource& source, const std::string& name, const ReadOptions& options) {
    TextScanner text(bytes);
    SpbrFile file;
    HeaderParser header(name, options, file.settings);
    std::string_view line;
    bool binary = false, found = false;
    while (text.NextLine(line)) {
        line = Trim(line);
        if (line.empty()) continue;
        if (line.starts_with("#/SPBR_Binary_Data")) binary = true, found = true;
        else if (line.starts_with("#/SPBR_ASCII_Data")) found = true;
        break;
    }
    if (!found) return Fail(name + ": not an SPBR file (the first line must be #/SPBR_ASCII_Data or #/SPBR_Binary_Data)");
    PointCloud& cloud = file.cloud;

    if (binary) {
        bool ended = false;
        while (text.NextLine(line)) {
            line = Trim(line);
            if (line.starts_with("#/EndHeader")) {
                ended = true;
                break;
            }
            if (line.starts_with("#/")) {
                LUCENT_TRY(header.Apply(line, text.LineNumber()));
            } else if (!line.empty() && line[0] != '#') {
                return Fail(name + ":" + Num(text.LineNumber()) + ": binary SPBR header line is not a directive");
            }
        }
        if (!ended) return Fail(name + ": binary SPBR header has no #/EndHeader");
        const std::uint64_t dataStart = text.Offset(), dataBytes = source.Size() - dataStart;
        const std::uint64_t available = dataBytes / kRecordBytes;
        std::uint64_t n = available;
        if (!file.settings.numParticles) {
            Warn(options, name + ": no #/NumParticles; reading the " + Num(available) + " records the file holds");
        } else if (*file.settings.numParticles != available || dataBytes % kRecordBytes != 0) {
            n = std::min(*file.settings.numParticles, available);
            Warn(options, name + ": #/NumParticles says " + Num(*file.settings.numParticles) + ", the file holds " + Num(available) +
                              " records" + (dataBytes % kRecordBytes ? " and a partial one" : "") + "; using " + Num(n));
        }
        const std::size_t count = std::size_t(n);
        cloud.x.resize(count), cloud.y.resize(count), cloud.z.resize(count);
        cloud.nx.resize(count), cloud.ny.resize(count), cloud.nz.resize(count);
        cloud.rgba.resize(count);
        // ~8 MiB blocks read in turn, each split between the threads.
        const std::size_t blockRecords = BlockRecords(kRecordBytes);
        for (std::size_t block = 0; block < count; block += blockRecords) {
            const std::size_t m = std::min(count - block, blockRecords);
            auto view = source.View(dataStart + std::uint64_t(block) * kRecordBytes, m * kRecordBytes, name);
            if (!view) return Fail(view.error());
            const std::uint8_t* records = view->data();
#pragma omp parallel for schedule(static)
            for (std::int64_t j = 0; j < std::int64_t(m); ++j) {
                const std::uint8_t* r = records + std::size_t(j) * kRecordBytes;
                const std::size_t i = block + std::size_t(j);
                cloud.x[i] = Load<float>(r), cloud.y[i] = Load<float>(r + 4), cloud.z[i] = Load<float>(r + 8);
                cloud.nx[i] = Load<float>(r + 12), cloud.ny[i] = Load<float>(r + 16), cloud.nz[i] = Load<float>(r + 20);
                cloud.rgba[i] = PackRgb(r[24], r[25], r[26]);
            }
            ReportProgress(options.progress, "reading " + name, double(block + m) / double(count));
        }
    } else {
        // Directives may sit anywhere in ASCII files; data lines have 3, 6 or 9 fields.
        std::string_view f[10];
        bool originSet = false;
        if (file.settings.numParticles) cloud.Reserve(std::min<std::size_t>(*file.settings.numParticles, text.Size() / 6));
        std::size_t kind = 0;  // fields per data line, fixed by the first one
        while (text.NextLine(line)) {
            const std::string_view t = Trim(line);
            if (t.empty()) continue;
            if (t[0] == '#') {
                if (t.starts_with("#/")) {
                    LUCENT_TRY(header.Apply(t, text.LineNumber()));
                    if (t.starts_with("#/NumParticles") && cloud.Empty())
                        cloud.Reserve(std::min<std::size_t>(*file.settings.numParticles, (text.Size() - text.Offset()) / 6 + 1));
                }
                continue;
            }
            const std::size_t k = SplitFields(t, f, 10);
            const std::string where = name + ":" + Num(text.LineNumber());
            if (k != 3 && k != 6 && k != 9) return Fail(where + ": expected 3, 6 or 9 fields, got " + Num(k));
            if (kind == 0) {
                kind = k;
                if (k >= 6) cloud.nx.reserve(cloud.x.capacity()), cloud.ny.reserve(cloud.x.capacity()), cloud.nz.reserve(cloud.x.capacity());
                if (k == 9) cloud.rgba.reserve(cloud.x.capacity());
            } else if (k != kind) {
                return Fail(where + ": expected " + Num(kind) + " fields like the first point, got " + Num(k));
            }
            double v[9];
            for (std::size_t i = 0; i < k; ++i)
                if (!ParseNumber(f[i], v[i]))
                    return Fail(where + ": field " + Num(i + 1) + " '" + std::string(f[i].substr(0, 40)) + "' is not a number");
            if (!originSet) {
                for (int a = 0; a < 3; ++a) cloud.origin[a] = std::isfinite(v[a]) ? std::round(v[a]) : 0.0;
                originSet = true;
            }
            cloud.x.push_back(float(v[0] - cloud.origin[0]));
            cloud.y.push_back(float(v[1] - cloud.origin[1]));
            cloud.z.push_back(float(v[2] - cloud.origin[2]));
            if (k >= 6) cloud.nx.push_back(float(v[3])), cloud.ny.push_back(float(v[4])), cloud.nz.push_back(float(v[5]));
            if (k == 9) {
                auto byte = [](double x) { return std::uint8_t(std::clamp(std::isfinite(x) ? std::lround(x) : 0L, 0L, 255L)); };
                cloud.rgba.push_back(PackRgb(byte(v[6]), byte(v[7]), byte(v[8])));
            }
            if ((cloud.Size() & 0xFFFF) == 0)
                ReportProgress(options.progress, "reading " + name, double(text.Offset()) / double(text.Size()));
        }
        if (file.settings.numParticles && *file.settings.numParticles != cloud.Size())
            Warn(options, name + ": #/NumParticles says " + Num(*file.settings.numParticles) + ", the file holds " +
                              Num(cloud.Size()) + " points; using " + Num(cloud.Size()));
    }
    ApplyFrame(file);
    return file;
}

}  // namespace

Result<SpbrFile> DecodeSpbr(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    ByteSource source = ByteSource::Memory(bytes);
    return Decode(bytes, source, name, options);
}

Result<SpbrFile> ReadSpbrFile(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string name = path.string();
    // Binary files stream their records with pread; ASCII ones are scanned from a map.
    auto source = ByteSource::File(path);
    if (!source) return Fail(source.error());
    constexpr std::string_view kBinary = "#/SPBR_Binary_Data";
    auto head = source->View(0, std::size_t(std::min<std::uint64_t>(source->Size(), 1 << 20)), name);
    if (!head) return Fail(head.error());
    const std::string_view start(reinterpret_cast<const char*>(head->data()), head->size());
    if (Trim(start.substr(0, 64)).starts_with(kBinary)) {
        const std::vector<std::uint8_t> header(head->begin(), head->end());  // View is reused for records
        return Decode(header, *source, name, options);
    }
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    ByteSource memory = ByteSource::Memory(AsUnsigned(mapped->Bytes()));
    return Decode(AsUnsigned(mapped->Bytes()), memory, name, options);
}

Result<PointCloud> ReadSpbr(const std::filesystem::path& path, const ReadOptions& options) {
    auto file = ReadSpbrFile(path, options);
    if (!file) return Fail(file.error());
    return std::move(file->cloud);
}

namespace {
std::string Directives(const SpbrSettings& s) {
    std::string out;
    char buf[256];
    auto rgb = [&](const char* key, const SpbrSettings::Rgb& c) {
        std::snprintf(buf, sizeof buf, "%s %d %d %d\n", key, c[0], c[1], c[2]);
        out += buf;
    };
    auto vec = [&](const char* key, const Eigen::Vector3d& v) {
        std::snprintf(buf, sizeof buf, "%s %.17g %.17g %.17g\n", key, v.x(), v.y(), v.z());
        out += buf;
    };
    if (s.repeatLevel) out += "#/RepeatLevel " + std::to_string(*s.repeatLevel) + "\n";
    if (s.imageResolutionPx) out += "#/ImageResolution " + std::to_string(*s.imageResolutionPx) + "\n";
    if (s.background) rgb("#/BGColorRGBByte", *s.background);
    if (s.forcedColour) rgb("#/ColorRGBByte", *s.forcedColour);
    if (s.shading) out += std::string("#/Shading ") + (*s.shading ? "1" : "0") + "\n";
    if (s.lambert) {
        std::snprintf(buf, sizeof buf, "#/LambertShading %g %g\n", double(s.lambert->kd), double(s.lambert->ka));
        out += buf;
    }
    if (s.phong) {
        std::snprintf(buf, sizeof buf, "#/PhongShading %g %g %g %g\n", double(s.phong->kd), double(s.phong->ka),
                      double(s.phong->ks), double(s.phong->shininess));
        out += buf;
    }
    if (s.cameraPosition) vec("#/CameraPosition", *s.cameraPosition);
    if (s.lookAt) vec("#/LookAt", *s.lookAt);
    if (s.viewAngleDeg) {
        std::snprintf(buf, sizeof buf, "#/ViewAngle %.17g\n", *s.viewAngleDeg);
        out += buf;
    }
    if (s.cameraZoom) {
        std::snprintf(buf, sizeof buf, "#/CameraZoom %.17g\n", *s.cameraZoom);
        out += buf;
    }
    if (s.orthographic) out += *s.orthographic ? "#/OrthogonalCamera\n" : "#/PerspectiveCamera\n";
    return out;
}
}  // namespace

Result<void> WriteSpbrFile(const PointCloud& cloud, const SpbrSettings& settings, const std::filesystem::path& path,
                           const WriteOptions& options) {
    const std::string name = path.string();
    LUCENT_TRY(cloud.Validate());
    const std::size_t n = cloud.Size();
    std::string head = "#/SPBR_Binary_Data\n";
    char buf[160];
    // Geometry directives of `settings` were applied on reading; only the origin is written.
    std::snprintf(buf, sizeof buf, "#/Origin %.17g %.17g %.17g\n", cloud.origin.x(), cloud.origin.y(), cloud.origin.z());
    head += buf;
    head += Directives(settings);
    head += "#/NumParticles " + std::to_string(n) + "\n#/EndHeader\n";

    auto out = AtomicFile::Create(path);
    if (!out) return Fail(out.error());
    LUCENT_TRY(out->Write(head));
    constexpr std::size_t kChunk = 1 << 16;
    std::vector<std::uint8_t> buffer(kChunk * kRecordBytes);
    for (std::size_t begin = 0; begin < n; begin += kChunk) {
        const std::size_t end = std::min(n, begin + kChunk);
        std::uint8_t* r = buffer.data();
        for (std::size_t i = begin; i < end; ++i, r += kRecordBytes) {
            const float v[6] = {cloud.x[i], cloud.y[i], cloud.z[i], cloud.HasNormals() ? cloud.nx[i] : 0.f,
                                cloud.HasNormals() ? cloud.ny[i] : 0.f, cloud.HasNormals() ? cloud.nz[i] : 0.f};
            std::memcpy(r, v, sizeof v);
            const std::uint32_t c = cloud.HasColour() ? cloud.rgba[i] : PackRgb(128, 128, 128);
            r[24] = Red(c), r[25] = Green(c), r[26] = Blue(c);
        }
        LUCENT_TRY(out->Write(std::as_bytes(std::span(buffer.data(), (end - begin) * kRecordBytes))));
        ReportProgress(options.progress, "writing " + name, double(end) / double(n));
    }
    return out->Commit();
}

Result<void> WriteSpbr(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options) {
    return WriteSpbrFile(cloud, SpbrSettings{}, path, options);
}

}  // namespace lucent::io
