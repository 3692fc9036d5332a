// PLY read (and write) speed in MB/s of file bytes. Each input is written once into a
// temporary folder outside the timed loop; the file is then in the page cache, so the
// figure is decoding speed, not disk speed.
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "lucent/core/Random.h"
#include "lucent/io/PlyReader.h"
#include "lucent/io/PlyWriter.h"

namespace lucent::io {
namespace {

// xyz float, rgb uchar, normals float: 27 bytes per point in binary. With an intensity
// attribute (29 bytes) the reader leaves its one-pass path for the per-column loops.
PointCloud MakeCloud(std::size_t n, bool intensity = false) {
    Rng rng(7);
    const auto position = [&] { return rng.Uniform(-50.f, 50.f); };
    const auto unit = [&] { return rng.Uniform(-1.f, 1.f); };
    PointCloud c;
    c.x.resize(n), c.y.resize(n), c.z.resize(n), c.rgba.resize(n), c.nx.resize(n), c.ny.resize(n), c.nz.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        c.x[i] = position(), c.y[i] = position(), c.z[i] = position();
        const std::uint64_t bits = rng.NextU64();
        c.rgba[i] = PackRgb(std::uint8_t(bits), std::uint8_t(bits >> 8), std::uint8_t(bits >> 16));
        c.nx[i] = unit(), c.ny[i] = unit(), c.nz[i] = unit();
    }
    if (intensity) {
        Attribute a("intensity", ScalarType::UInt16, n);
        for (auto& v : a.As<std::uint16_t>()) v = std::uint16_t(rng.NextU64());
        c.attributes.push_back(std::move(a));
    }
    return c;
}

class TempFiles {
public:
    TempFiles() : dir_(std::filesystem::temp_directory_path() / ("lucent_io_bench_" + std::to_string(::getpid()))) {
        std::filesystem::create_directories(dir_);
    }
    ~TempFiles() { std::filesystem::remove_all(dir_); }

    // The PLY file of n points in the given encoding, written on first use.
    const std::filesystem::path& Ply(std::size_t n, bool binary, bool intensity) {
        auto& path = files_[{n, binary, intensity}];
        if (path.empty()) {
            path = dir_ / ((binary ? "binary_" : "ascii_") + std::to_string(n) + (intensity ? "_i" : "") + ".ply");
            WriteOptions options;
            options.binary = binary;
            if (!WritePly(MakeCloud(n, intensity), path, options)) std::abort();
        }
        return path;
    }
    const std::filesystem::path& Dir() const { return dir_; }

private:
    std::filesystem::path dir_;
    std::map<std::tuple<std::size_t, bool, bool>, std::filesystem::path> files_;
};

TempFiles& Files() {
    static TempFiles files;
    return files;
}

void Read(benchmark::State& state, bool binary, bool intensity = false) {
    const std::size_t n = std::size_t(state.range(0));
    const auto& path = Files().Ply(n, binary, intensity);
    const auto bytes = std::filesystem::file_size(path);
    for (auto _ : state) {
        auto cloud = ReadPly(path);
        if (!cloud || cloud->Size() != n) {
            state.SkipWithError("read failed");
            break;
        }
        benchmark::DoNotOptimize(cloud->x.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
}

void BM_PlyReadBinary(benchmark::State& state) { Read(state, true); }
void BM_PlyReadBinaryWithAttribute(benchmark::State& state) { Read(state, true, true); }
void BM_PlyReadAscii(benchmark::State& state) { Read(state, false); }

void Write(benchmark::State& state, bool binary) {
    const std::size_t n = std::size_t(state.range(0));
    const PointCloud cloud = MakeCloud(n);
    const auto path = Files().Dir() / "written.ply";
    WriteOptions options;
    options.binary = binary;
    for (auto _ : state)
        if (!WritePly(cloud, path, options)) {
            state.SkipWithError("write failed");
            break;
        }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(std::filesystem::file_size(path)));
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(n));
}

void BM_PlyWriteBinary(benchmark::State& state) { Write(state, true); }
void BM_PlyWriteAscii(benchmark::State& state) { Write(state, false); }

BENCHMARK(BM_PlyReadBinary)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlyReadBinaryWithAttribute)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlyReadAscii)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlyWriteBinary)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlyWriteAscii)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace lucent::io
