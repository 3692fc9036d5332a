#pragma once
// Decodes the point records of a LAZ file chunk by chunk, in parallel (OpenMP), and hands
// each chunk's records to the caller from the thread that decoded it. Chunks are
// independent, so a chunk's rows in the output are fixed by the table (its first point
// is the sum of earlier counts) and the result is the same for any thread count.
//
// Memory: per thread, one chunk's compressed bytes (read by that thread with pread) and
// its decoded records (50,000 x 34 B = 1.7 MB for format 3), about 2.3 MB for format 3;
// under the 8 MiB block a LAS read holds on two threads. No copy of the decoded file is
// ever made.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/io/ByteSource.h"
#include "lucent/io/laz/ChunkCodec.h"
#include "lucent/io/laz/ChunkTable.h"
#include "lucent/io/laz/LaszipVlr.h"

namespace lucent::io::laz {

struct LazPointData {
    LaszipVlr vlr;
    std::uint64_t pointDataOffset = 0;
    std::uint64_t dataEnd = 0;  // first byte after the point data (EVLRs or end of file)
    std::uint64_t pointCount = 0;
    std::size_t recordLength = 0;
};

// The points [first, end) of the file that are wanted (an MPI rank's share). Chunks that
// hold none of them are neither read nor decoded, where a chunk table says where each
// starts; without one, every chunk is decoded and handed on.
struct PointRange {
    std::uint64_t first = 0, end = ~std::uint64_t(0);
};

// Called with `count` records of `recordLength` bytes, back to back, for the points
// [firstPoint, firstPoint + count). Concurrent calls come from different threads for
// different chunks, in no particular order.
// `beforeBatch(first, end)` runs on the calling thread before each batch of whole chunks,
// which hold the points [first, end), so the caller can grow its storage.
using ChunkSink = std::function<void(std::uint64_t firstPoint, const std::uint8_t* records, std::size_t count)>;
using BatchHook = std::function<void(std::uint64_t firstPoint, std::uint64_t endPoint)>;

// Reads the chunk table and decodes every chunk. Errors name the file and the chunk:
// "site.laz: chunk 3 of 20 (from byte 5120400): truncated after 4096 of 50000 points".
// A batch holds whole chunks up to `batchRecordBytes` of decoded records (at least one
// chunk); the threads wait for each other at its end, so a caller that keeps no batch
// buffer (the hook only grows storage) asks for large ones.
constexpr std::uint64_t kDefaultBatchRecordBytes = std::uint64_t(16) << 20;
Result<void> DecodeLazPoints(ByteSource& source, const LazPointData& data, const ChunkRequest& request,
                             const PointRange& range, const std::string& name, const BatchHook& beforeBatch, const ChunkSink& sink,
                             const std::function<void(std::string_view)>& warn, const ProgressFn& progress,
                             std::uint64_t batchRecordBytes = kDefaultBatchRecordBytes);

}  // namespace lucent::io::laz
