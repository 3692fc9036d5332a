// Reader throughput from the page cache. Each format's file is generated once (in
// $TMPDIR), read once untimed so that its pages are cached, then read per iteration.
// Bytes processed: the file's bytes for uncompressed formats; for compressed PCD the
// decompressed record bytes (what LZF produced), for E57 the bytes of the decoded values.
// The size in each name is the point count.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>
#include <lzf.h>

#include "E57Builder.h"
#include "lucent/core/Random.h"
#include "lucent/io/E57Reader.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/PcdReader.h"
#include "lucent/io/PlyReader.h"
#include "lucent/io/PlyWriter.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/io/TextReaders.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

// A UTM-placed scan-like cloud: intensity, colour, classification, gps time.
PointCloud MakeCloud(std::size_t n) {
    PointCloud c;
    c.origin = {512000.0, 4123000.0, 100.0};
    c.Resize(n);
    c.rgba.resize(n);
    Attribute intensity("intensity", ScalarType::UInt16, n), cls("classification", ScalarType::UInt8, n),
        gps("gps_time", ScalarType::Float64, n);
    for (std::size_t i = 0; i < n; ++i) {
        c.x[i] = 500.f * UnitFloat(HashIndex(1, i, 0));
        c.y[i] = 500.f * UnitFloat(HashIndex(1, i, 1));
        c.z[i] = 30.f * UnitFloat(HashIndex(1, i, 2));
        c.rgba[i] = PackRgb(std::uint8_t(i), std::uint8_t(i >> 3), std::uint8_t(i >> 6));
        intensity.As<std::uint16_t>()[i] = std::uint16_t(i * 7);
        cls.As<std::uint8_t>()[i] = std::uint8_t(i % 7);
        gps.As<double>()[i] = double(i) * 1e-5;
    }
    c.attributes = {intensity, cls, gps};
    return c;
}

fs::path Dir() {
    const char* tmp = std::getenv("TMPDIR");
    fs::path dir = fs::path(tmp ? tmp : "/tmp") / "lucent_io_bench";
    fs::create_directories(dir);
    return dir;
}

void WriteFile(const fs::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
}

struct Sample {
    fs::path path;
    std::size_t decodedBytes = 0;  // for compressed formats
};

// Generates (once per format and size) the file a benchmark reads.
const Sample& Prepare(const std::string& format, std::size_t n) {
    static std::map<std::string, Sample> cache;
    const std::string key = format + std::to_string(n);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    Sample s;
    s.path = Dir() / (std::to_string(n) + "." + format);
    const PointCloud cloud = MakeCloud(n);
    if (format == "las") {
        (void)WriteLas(cloud, s.path, {});
    } else if (format == "spbr") {
        (void)WriteSpbr(cloud, s.path, {});
    } else if (format == "ply") {
        (void)WritePly(cloud, s.path, {});
    } else if (format == "pcd" || format == "lzf.pcd") {
        // x y z rgb (float32 x3 + uint32), as PCL writes them.
        const bool compressed = format == "lzf.pcd";
        std::string header = "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(n) +
                             "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA " +
                             (compressed ? "binary_compressed\n" : "binary\n");
        std::vector<std::uint8_t> body(n * 16);
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t rgb = (std::uint32_t(Red(cloud.rgba[i])) << 16) | (std::uint32_t(Green(cloud.rgba[i])) << 8) | Blue(cloud.rgba[i]);
            const float v[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
            if (compressed) {  // column-major
                for (int a = 0; a < 3; ++a) std::memcpy(body.data() + std::size_t(a) * n * 4 + i * 4, &v[a], 4);
                std::memcpy(body.data() + 3 * n * 4 + i * 4, &rgb, 4);
            } else {
                std::memcpy(body.data() + i * 16, v, 12);
                std::memcpy(body.data() + i * 16 + 12, &rgb, 4);
            }
        }
        std::vector<std::uint8_t> file(header.begin(), header.end());
        if (compressed) {
            std::vector<std::uint8_t> packed(body.size() + body.size() / 16 + 64);
            const unsigned size = lzf_compress(body.data(), unsigned(body.size()), packed.data(), unsigned(packed.size()));
            const std::uint32_t sizes[2] = {size, std::uint32_t(body.size())};
            file.insert(file.end(), reinterpret_cast<const std::uint8_t*>(sizes), reinterpret_cast<const std::uint8_t*>(sizes) + 8);
            file.insert(file.end(), packed.begin(), packed.begin() + size);
            s.decodedBytes = body.size();
        } else {
            file.insert(file.end(), body.begin(), body.end());
        }
        WriteFile(s.path, file.data(), file.size());
    } else if (format == "pts") {
        std::string text = std::to_string(n) + "\n";
        char line[160];
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector3d w = cloud.World(i);
            const int len = std::snprintf(line, sizeof line, "%.3f %.3f %.3f %d %d %d %d\n", w.x(), w.y(), w.z(),
                                          int(i % 4096) - 2048, Red(cloud.rgba[i]), Green(cloud.rgba[i]), Blue(cloud.rgba[i]));
            text.append(line, std::size_t(len));
        }
        WriteFile(s.path, text.data(), text.size());
    } else if (format == "e57") {
        // float32 x y z + 8-bit colour per scan record, packets of 4000 records.
        test::E57Builder b;
        std::vector<std::vector<test::Bytes>> packets;
        for (std::size_t begin = 0; begin < n; begin += 4000) {
            const std::size_t end = std::min(n, begin + 4000);
            std::vector<float> xs, ys, zs;
            std::vector<std::uint64_t> r, g, bl;
            for (std::size_t i = begin; i < end; ++i) {
                xs.push_back(cloud.x[i]), ys.push_back(cloud.y[i]), zs.push_back(cloud.z[i]);
                r.push_back(Red(cloud.rgba[i])), g.push_back(Green(cloud.rgba[i])), bl.push_back(Blue(cloud.rgba[i]));
            }
            packets.push_back({test::Raw(xs), test::Raw(ys), test::Raw(zs), test::PackBits(r, 8), test::PackBits(g, 8), test::PackBits(bl, 8)});
        }
        const auto offset = b.AddSection(packets);
        const std::string colour = "<colorRed type=\"Integer\" minimum=\"0\" maximum=\"255\"/><colorGreen type=\"Integer\" minimum=\"0\" "
                                   "maximum=\"255\"/><colorBlue type=\"Integer\" minimum=\"0\" maximum=\"255\"/>";
        const std::string xml =
            "<?xml version=\"1.0\"?><e57Root type=\"Structure\"><data3D type=\"Vector\"><vectorChild type=\"Structure\">"
            "<points type=\"CompressedVector\" fileOffset=\"" + std::to_string(offset) + "\" recordCount=\"" + std::to_string(n) +
            "\"><prototype type=\"Structure\"><cartesianX type=\"Float\" precision=\"single\"/><cartesianY type=\"Float\" "
            "precision=\"single\"/><cartesianZ type=\"Float\" precision=\"single\"/>" + colour +
            "</prototype></points></vectorChild></data3D></e57Root>";
        const test::Bytes file = b.Finish(xml);
        WriteFile(s.path, file.data(), file.size());
        s.decodedBytes = n * 15;
    }
    return cache[key] = s;
}

template <class Read>
void ReadBench(benchmark::State& state, const std::string& format, Read read) {
    const Sample& s = Prepare(format, std::size_t(state.range(0)));
    const std::size_t fileBytes = fs::file_size(s.path);
    if (!read(s.path)) {  // also warms the page cache
        state.SkipWithError("read failed");
        return;
    }
    for (auto _ : state) {
        auto cloud = read(s.path);
        benchmark::DoNotOptimize(cloud);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(s.decodedBytes ? s.decodedBytes : fileBytes));
    state.counters["file_MB"] = double(fileBytes) / 1e6;
}

auto Quiet() {
    ReadOptions o;
    o.warn = [](std::string_view) {};
    return o;
}

void BM_ReadLas(benchmark::State& s) { ReadBench(s, "las", [](const fs::path& p) { return ReadLas(p, Quiet()); }); }
void BM_ReadSpbrBinary(benchmark::State& s) { ReadBench(s, "spbr", [](const fs::path& p) { return ReadSpbr(p, Quiet()); }); }
void BM_ReadPcdBinary(benchmark::State& s) { ReadBench(s, "pcd", [](const fs::path& p) { return ReadPcd(p, Quiet()); }); }
void BM_ReadPcdCompressed(benchmark::State& s) { ReadBench(s, "lzf.pcd", [](const fs::path& p) { return ReadPcd(p, Quiet()); }); }
void BM_ReadPtsText(benchmark::State& s) { ReadBench(s, "pts", [](const fs::path& p) { return ReadPts(p, Quiet()); }); }
void BM_ReadE57(benchmark::State& s) { ReadBench(s, "e57", [](const fs::path& p) { return ReadE57(p, Quiet()); }); }
void BM_ReadPlyBinary(benchmark::State& s) { ReadBench(s, "ply", [](const fs::path& p) { return ReadPly(p, Quiet()); }); }

constexpr std::int64_t kPoints = 4'000'000;
BENCHMARK(BM_ReadLas)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadSpbrBinary)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPcdBinary)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPcdCompressed)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadE57)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPtsText)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadPlyBinary)->Arg(kPoints)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace lucent::io

BENCHMARK_MAIN();
