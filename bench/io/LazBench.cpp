// LAZ decode and encode throughput (points/s) at 1 and 2 threads, from memory, on a
// format-3 LAZ of the generated building: LUCENT_LAZ_BENCH_SOURCE names a point cloud
// (bench/laz.sh generates `lucent generate building --points 10000000`), which is given
// a GPS time per point in scan order and written once as LAZ to $TMPDIR/lucent_laz_bench.
// Decoding: to raw records (BM_LazDecodeRecords, what laz-perf does) and to Lucent's
// columns (BM_LazReadCloud, what `lucent render` pays). Encoding: records to a LAZ file
// in $TMPDIR (page cache). Times are wall clock; on a shared machine read the CPU column
// too (1 thread: CPU time = that thread's time).
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "lucent/io/ByteSource.h"
#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

struct Inputs {
    std::vector<std::uint8_t> laz;      // the file's bytes
    std::vector<std::uint8_t> records;  // its decoded records
    LasFileParts parts;                 // its header and VLRs, for re-encoding
    std::size_t points = 0;
    bool ok = false;
};

std::vector<std::uint8_t> Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

const Inputs& GetInputs() {
    static const Inputs inputs = [] {
        Inputs in;
        const char* source = std::getenv("LUCENT_LAZ_BENCH_SOURCE");
        if (!source) return in;
        const char* tmp = std::getenv("TMPDIR");
        const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "lucent_laz_bench";
        fs::create_directories(dir);
        const fs::path laz = dir / (fs::path(source).stem().string() + "_f3.laz");
        if (!fs::exists(laz)) {
            auto cloud = ReadPointCloud(source);
            if (!cloud) {
                std::fprintf(stderr, "%s\n", cloud.error().c_str());
                return in;
            }
            const std::size_t n = cloud->Size();
            Attribute gps("gps_time", ScalarType::Float64, n);
            for (std::size_t i = 0; i < n; ++i) gps.As<double>()[i] = 250000.0 + double(i) * 2.5e-6;  // 400 kHz scanner
            cloud->attributes.push_back(std::move(gps));
            cloud->nx.clear(), cloud->ny.clear(), cloud->nz.clear();  // format 3 records, no extra bytes
            if (auto ok = WriteLaz(*cloud, laz, {}); !ok) {
                std::fprintf(stderr, "%s\n", ok.error().c_str());
                return in;
            }
        }
        in.laz = Slurp(laz);
        auto parts = ReadLasParts(laz, {});
        if (!parts) return in;
        in.parts = std::move(*parts);
        const std::size_t stride = ReadLasHeader(laz)->recordLength;
        auto ok = DecodeLasRecords(in.laz, laz.string(), [&](const std::uint8_t* r, std::size_t count) -> Result<void> {
            in.records.insert(in.records.end(), r, r + count * stride);
            return {};
        }, {});
        in.points = in.records.size() / stride;
        in.ok = ok.has_value() && in.points > 0;
        std::fprintf(stderr, "%s: %zu points, %zu LAZ bytes (%.2f bytes/point)\n", laz.c_str(), in.points, in.laz.size(),
                     double(in.laz.size()) / double(in.points));
        return in;
    }();
    return inputs;
}

// Decoding to raw records, each chunk into its thread's buffer (as laz-perf decodes
// into the caller's buffer), no copy after.
void BM_LazDecodeRecords(benchmark::State& state) {
    const Inputs& in = GetInputs();
    if (!in.ok) return state.SkipWithError("set LUCENT_LAZ_BENCH_SOURCE (see bench/laz.sh)");
    omp_set_num_threads(int(state.range(0)));
    auto layout = DecodeLazLayout(in.laz, "bench.laz");
    if (!layout) return state.SkipWithError(layout.error().c_str());
    for (auto _ : state) {
        ByteSource source = ByteSource::Memory(in.laz);
        auto ok = laz::DecodeLazPoints(source, *layout, {}, {}, "bench.laz", {},
                                       [](std::uint64_t, const std::uint8_t* r, std::size_t) { benchmark::DoNotOptimize(r); }, {}, {});
        if (!ok) return state.SkipWithError(ok.error().c_str());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(in.points));
}

void BM_LazReadCloud(benchmark::State& state) {
    const Inputs& in = GetInputs();
    if (!in.ok) return state.SkipWithError("set LUCENT_LAZ_BENCH_SOURCE (see bench/laz.sh)");
    omp_set_num_threads(int(state.range(0)));
    for (auto _ : state) {
        auto cloud = DecodeLas(in.laz, "bench.laz", {});
        if (!cloud) return state.SkipWithError(cloud.error().c_str());
        benchmark::DoNotOptimize(cloud->x.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(in.points));
}

void BM_LazEncode(benchmark::State& state) {
    const Inputs& in = GetInputs();
    if (!in.ok) return state.SkipWithError("set LUCENT_LAZ_BENCH_SOURCE (see bench/laz.sh)");
    omp_set_num_threads(int(state.range(0)));
    const char* tmp = std::getenv("TMPDIR");
    const fs::path out = fs::path(tmp ? tmp : "/tmp") / "lucent_laz_bench" / "encoded.laz";
    for (auto _ : state) {
        auto writer = LasFileWriter::Create(out, in.parts, true, {});
        if (!writer) return state.SkipWithError(writer.error().c_str());
        if (auto ok = writer->Append(in.records.data(), in.points); !ok) return state.SkipWithError(ok.error().c_str());
        if (auto ok = writer->Finish(); !ok) return state.SkipWithError(ok.error().c_str());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(in.points));
}

BENCHMARK(BM_LazDecodeRecords)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LazReadCloud)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LazEncode)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace lucent::io

BENCHMARK_MAIN();
