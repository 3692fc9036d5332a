#pragma once
// The LAZ chunk table: where each chunk starts and how many points it holds, so chunks
// can be decoded independently (in parallel, in table order).
//
// File layout (compressors 2 and 3): at the point data offset an i64 gives the table's
// position (-1: the writer could not seek back and put the position in the file's last 8
// bytes). Chunks follow the i64. The table: u32 version 0, u32 chunk count, then one
// arithmetic-coded stream of, per chunk, its point count (variable chunk size only) and
// its byte size, each a 32-bit IntegerCompressor value predicted by the previous chunk's.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lucent/core/Result.h"
#include "lucent/io/ByteSource.h"
#include "lucent/io/laz/LaszipVlr.h"

namespace lucent::io::laz {

struct ChunkTable {
    // Chunk k spans [starts[k], starts[k + 1]); starts has one entry more than counts.
    // Without a usable table (sequential reading) only starts[0] is known and `counts`
    // holds the chunk size's worth per chunk, the last one short.
    std::vector<std::uint64_t> starts;
    std::vector<std::uint64_t> counts;
    bool sequential = false;
    std::uint64_t dataEnd = 0;  // where point data ends (the table, EVLRs or end of file)

    std::size_t Chunks() const { return counts.size(); }
};

// Reads the table of a LAZ file whose point data starts at `pointDataOffset` and ends by
// `dataEnd` (the first EVLR, or the file's end), and checks it against the header's
// `pointCount`. Compressor 1 gives one chunk of all points. A missing or unreadable table
// with a fixed chunk size falls back to sequential reading (with a warning); with
// variable chunks that is an error. Errors name the file.
Result<ChunkTable> ReadChunkTable(ByteSource& source, std::uint64_t pointDataOffset, std::uint64_t dataEnd,
                                  const LaszipVlr& vlr, std::uint64_t pointCount, const std::string& name,
                                  const std::function<void(std::string_view)>& warn);

// The table's bytes (version, count, coded sizes) for chunks of `sizes` bytes holding
// `counts` points; counts are written only when `variable`.
std::vector<std::uint8_t> EncodeChunkTable(std::span<const std::uint64_t> sizes, std::span<const std::uint64_t> counts,
                                           bool variable);

}  // namespace lucent::io::laz
