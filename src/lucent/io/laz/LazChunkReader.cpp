#include "lucent/io/laz/LazChunkReader.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

#include <omp.h>

#include "lucent/io/laz/LazRegistry.h"

namespace lucent::io::laz {
namespace {

std::string Num(std::uint64_t v) { return std::to_string(v); }

// Each thread's buffers are reserved once, up front, for the largest chunk (capped here;
// a larger one grows them): buffers that grow step by step free mapped blocks, which makes
// glibc raise its mmap threshold and keep later blocks on the heap, so the read's peak
// memory would depend on the order of chunk sizes.
constexpr std::uint64_t kReserveCap = std::uint64_t(8) << 20;

std::string ChunkWhere(const std::string& name, std::size_t k, std::size_t chunks, std::uint64_t start) {
    return name + ": chunk " + Num(k) + " of " + Num(chunks) + " (from byte " + Num(start) + ")";
}

}  // namespace

Result<void> DecodeLazPoints(ByteSource& source, const LazPointData& data, const ChunkRequest& request,
                             const PointRange& range, const std::string& name, const BatchHook& beforeBatch, const ChunkSink& sink,
                             const std::function<void(std::string_view)>& warn, const ProgressFn& progress,
                             std::uint64_t batchRecordBytes) {
    auto table = ReadChunkTable(source, data.pointDataOffset, data.dataEnd, data.vlr, data.pointCount, name, warn);
    if (!table) return Fail(table.error());
    const std::size_t chunks = table->Chunks();

    // One decoder and one record buffer per thread, made before the parallel loop.
    const int threads = std::max(1, omp_get_max_threads());
    std::vector<std::unique_ptr<ChunkDecoder>> decoders;
    for (int t = 0; t < threads; ++t) {
        auto d = MakeChunkDecoder(data.vlr, request, name);
        if (!d) return Fail(d.error());
        decoders.push_back(std::move(*d));
    }
    std::vector<std::vector<std::uint8_t>> buffers;
    buffers.resize(std::size_t(threads));
    const std::string reading = "reading " + name;

    std::uint64_t firstPoint = 0;
    if (table->sequential) {
        // No table: each chunk's end is known only once it is decoded. The window holds a
        // chunk even if it compressed to more than its raw size.
        std::uint64_t at = table->starts[0];
        for (std::size_t k = 0; k < chunks; ++k) {
            const std::uint64_t count = table->counts[k];
            if (beforeBatch) beforeBatch(firstPoint, firstPoint + count);
            const std::uint64_t window = std::min<std::uint64_t>(data.dataEnd - std::min(at, data.dataEnd),
                                                                 count * data.recordLength * 2 + (64u << 10));
            auto bytes = source.View(at, std::size_t(window), name);
            if (!bytes) return Fail(bytes.error());
            auto used = decoders[0]->Decode(*bytes, std::size_t(count), buffers[0]);
            if (!used) return Fail(ChunkWhere(name, k, chunks, at) + ": " + used.error());
            sink(firstPoint, buffers[0].data(), std::size_t(count));
            at += *used;
            firstPoint += count;
            ReportProgress(progress, reading, double(firstPoint) / double(std::max<std::uint64_t>(1, data.pointCount)));
        }
        return {};
    }

    std::vector<std::uint64_t> firstOf(chunks + 1, 0);
    std::uint64_t largestCount = 0, largestBytes = 0;
    for (std::size_t k = 0; k < chunks; ++k) {
        firstOf[k + 1] = firstOf[k] + table->counts[k];
        largestCount = std::max(largestCount, table->counts[k]);
        largestBytes = std::max(largestBytes, table->starts[k + 1] - table->starts[k]);
    }
    // Each thread reads its chunk's bytes itself (pread), so reading overlaps decoding and
    // no batch of compressed bytes is held.
    // From memory (tests, fuzzers) nothing is read and the record buffers grow as chunks
    // show their points, as the decoders do.
    std::vector<std::vector<std::uint8_t>> compressed(buffers.size());
    for (int t = 0; t < threads && source.FromFile(); ++t) {
        compressed[std::size_t(t)].reserve(std::size_t(std::min(largestBytes, kReserveCap)));
        buffers[std::size_t(t)].reserve(std::size_t(std::min(largestCount * data.recordLength, kReserveCap)));
    }
    // The chunks [firstChunk, endChunk) hold the wanted points.
    const auto firstChunk = std::size_t(std::upper_bound(firstOf.begin(), firstOf.end(), range.first) - firstOf.begin()) - 1;
    const auto endChunk = std::clamp(std::size_t(std::lower_bound(firstOf.begin(), firstOf.end(), range.end) - firstOf.begin()),
                                     std::min(firstChunk, chunks), chunks);
    const std::uint64_t wanted = std::max<std::uint64_t>(1, firstOf[endChunk] - firstOf[firstChunk]);
    std::vector<std::optional<std::string>> errors(chunks);
    for (std::size_t begin = firstChunk; begin < endChunk;) {
        std::size_t end = begin + 1;
        while (end < endChunk && (firstOf[end + 1] - firstOf[begin]) * data.recordLength <= batchRecordBytes) ++end;
        if (beforeBatch) beforeBatch(firstOf[begin], firstOf[end]);
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t kk = std::int64_t(begin); kk < std::int64_t(end); ++kk) {
            const auto k = std::size_t(kk);
            const int t = omp_get_thread_num();
            const std::uint64_t start = table->starts[k], size = table->starts[k + 1] - start;
            auto bytes = source.ViewInto(start, std::size_t(size), compressed[std::size_t(t)], name);
            if (!bytes) {
                errors[k] = bytes.error();
                continue;
            }
            auto& buffer = buffers[std::size_t(t)];
            auto used = decoders[std::size_t(t)]->Decode(*bytes, std::size_t(table->counts[k]), buffer);
            if (!used) {
                errors[k] = used.error();
                continue;
            }
            // Writers end each chunk where its decoder stops (LASzip checks the same): a
            // mismatch means a wrong point count (the header's, for fixed-size chunks) or
            // a corrupt chunk.
            if (*used != size) {
                errors[k] = "decoding its " + Num(table->counts[k]) + " points took " + Num(*used) +
                            " bytes, the chunk table gives it " + Num(size) + " (wrong point count or corrupt chunk)";
                continue;
            }
            sink(firstOf[k], buffer.data(), std::size_t(table->counts[k]));
        }
        for (std::size_t k = begin; k < end; ++k)
            if (errors[k]) return Fail(ChunkWhere(name, k, chunks, table->starts[k]) + ": " + *errors[k]);
        ReportProgress(progress, reading, double(firstOf[end] - firstOf[firstChunk]) / double(wanted));
        begin = end;
    }
    return {};
}

}  // namespace lucent::io::laz
