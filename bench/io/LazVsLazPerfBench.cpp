// LAZ decode and encode speed, for bench/laz_vs_lazperf.sh (which runs npm laz-perf on
// the same files beside it). Decodes the whole file into raw records in memory through
// the reader's path (chunk table, one decoder per thread, chunks in parallel), the file
// already in memory: the start-up (reading the file, header, VLRs) is timed apart.
//
//   lucent_laz_vs_lazperf_bench FILE.laz [--runs N] [--threads T] [--skip-layers] [--encode] [--cloud]
// --skip-layers: decode only what `lucent render` reads by default (x, y, z, colour,
// intensity, extra-bytes normals); layered chunks skip the other layers.
// --encode: also re-encode the decoded records into chunks of 50,000 (in parallel) and
// time that. --cloud: also read the file into Lucent's columns (DecodeLas, what `lucent
// render` pays), with --skip-layers the renderer's columns only. Prints one line per
// figure; "cpu" is the CPU time of the process (all threads) per run, a check on wall
// times taken on a shared machine.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "LazSamples.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/laz/LazChunkReader.h"
#include "lucent/io/laz/LazRegistry.h"

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double CpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace lucent;
    using namespace lucent::io;
    if (argc < 2) {
        std::fprintf(stderr, "usage: lucent_laz_vs_lazperf_bench FILE.laz [--runs N] [--threads T] [--skip-layers] [--encode]\n");
        return 1;
    }
    int runs = 3, threads = omp_get_max_threads();
    bool skipLayers = false, encode = false, cloud = false;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
        else if (a == "--skip-layers") skipLayers = true;
        else if (a == "--encode") encode = true;
        else if (a == "--cloud") cloud = true;
    }
    omp_set_num_threads(threads);

    const auto start = Clock::now();
    auto laz = test::LazSample::Read(argv[1]);
    if (!laz) {
        std::fprintf(stderr, "%s\n", laz.error().c_str());
        return 1;
    }
    const double startup = Since(start);
    const std::size_t stride = laz->vlr.RecordLength();
    const std::uint64_t n = laz->pointCount;
    laz::LazPointData data;
    data.vlr = laz->vlr;
    data.pointDataOffset = Load<std::uint32_t>(laz->bytes.data() + 96);
    data.dataEnd = laz->table.dataEnd;
    data.pointCount = n;
    data.recordLength = stride;
    // --skip-layers: what `lucent render` reads under its default colour rules
    // (pipelines::FieldsToRender): positions, colour, intensity, normals from extra bytes.
    laz::ChunkRequest request;
    if (skipLayers)
        request.classification = request.flags = request.scanAngle = request.userData = request.pointSource =
            request.gpsTime = request.nir = false;

    std::vector<std::uint8_t> records(std::size_t(n) * stride);
    std::vector<double> seconds, cpu;
    for (int r = 0; r < runs; ++r) {
        ByteSource source = ByteSource::Memory(laz->bytes);
        const auto t0 = Clock::now();
        const double c0 = CpuSeconds();
        // Batches as large as the read into columns takes (the records go straight to
        // their place, so none is kept per batch).
        auto ok = laz::DecodeLazPoints(
            source, data, request, {}, argv[1], [](std::uint64_t, std::uint64_t) {},
            [&](std::uint64_t first, const std::uint8_t* rec, std::size_t count) {
                std::memcpy(records.data() + first * stride, rec, count * stride);
            },
            {}, {}, std::uint64_t(256) << 20);
        seconds.push_back(Since(t0));
        cpu.push_back(CpuSeconds() - c0);
        if (!ok) {
            std::fprintf(stderr, "%s\n", ok.error().c_str());
            return 1;
        }
    }
    std::uint32_t checksum = 0;
    for (std::uint8_t b : records) checksum += b;
    const double decode = Median(seconds);
    std::printf("lucent decode: %llu points, format %d, %zu B/record, threads %d%s, startup %.3f s, decode median of %d %.3f s = %.2f M points/s, cpu %.3f s (checksum %u)\n",
                (unsigned long long)n, laz->pointFormat, stride, threads, skipLayers ? ", layers skipped" : "", startup, runs,
                decode, double(n) / decode / 1e6, Median(cpu), checksum);
    if (cloud) {
        ReadOptions options;
        if (skipLayers) {
            options.fields = PointFields::None();
            options.fields.colour = options.fields.intensity = options.fields.normals = true;
        }
        seconds.clear(), cpu.clear();
        for (int r = 0; r < runs; ++r) {
            const auto t0 = Clock::now();
            const double c0 = CpuSeconds();
            auto read = DecodeLas(laz->bytes, argv[1], options);
            seconds.push_back(Since(t0));
            cpu.push_back(CpuSeconds() - c0);
            if (!read) {
                std::fprintf(stderr, "%s\n", read.error().c_str());
                return 1;
            }
        }
        const double s = Median(seconds);
        std::printf("lucent read into columns: threads %d%s, median of %d %.3f s = %.2f M points/s, cpu %.3f s\n", threads,
                    skipLayers ? ", render's columns only" : "", runs, s, double(n) / s / 1e6, Median(cpu));
    }
    if (!encode) return 0;

    // Re-encode into chunks of 50,000 points, one encoder per thread.
    laz::LaszipVlr vlr = laz->vlr;
    vlr.chunkSize = 50000;
    const std::size_t chunkPoints = 50000;
    const std::size_t chunks = std::size_t((n + chunkPoints - 1) / chunkPoints);
    std::vector<std::unique_ptr<laz::ChunkEncoder>> encoders;
    for (int t = 0; t < threads; ++t) {
        auto e = laz::MakeChunkEncoder(vlr, argv[1]);
        if (!e) {
            std::fprintf(stderr, "%s\n", e.error().c_str());
            return 1;
        }
        encoders.push_back(std::move(*e));
    }
    std::vector<std::vector<std::uint8_t>> out(chunks);
    seconds.clear(), cpu.clear();
    std::size_t bytes = 0;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = Clock::now();
        const double c0 = CpuSeconds();
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t k = 0; k < std::int64_t(chunks); ++k) {
            const std::size_t first = std::size_t(k) * chunkPoints, count = std::min<std::size_t>(chunkPoints, std::size_t(n) - first);
            out[std::size_t(k)].clear();
            encoders[std::size_t(omp_get_thread_num())]->Encode(records.data() + first * stride, count, out[std::size_t(k)]);
        }
        seconds.push_back(Since(t0));
        cpu.push_back(CpuSeconds() - c0);
        bytes = 0;
        for (const auto& o : out) bytes += o.size();
    }
    const double enc = Median(seconds);
    std::printf("lucent encode: %llu points, threads %d, median of %d %.3f s = %.2f M points/s, cpu %.3f s, %zu bytes (%.1f%% of the records)\n",
                (unsigned long long)n, threads, runs, enc, double(n) / enc / 1e6, Median(cpu), bytes,
                100.0 * double(bytes) / double(records.size()));
    return 0;
}
