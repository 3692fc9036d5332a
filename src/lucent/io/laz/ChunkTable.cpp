#include "lucent/io/laz/ChunkTable.h"

#include "lucent/io/ByteReader.h"
#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"
#include "lucent/io/laz/IntegerCompressor.h"

namespace lucent::io::laz {
namespace {

std::string Num(std::uint64_t v) { return std::to_string(v); }

// Fixed-size chunks for `pointCount` points, positions unknown past the first.
ChunkTable Sequential(std::uint64_t chunksStart, std::uint64_t dataEnd, std::uint64_t chunkSize, std::uint64_t pointCount) {
    ChunkTable t;
    t.sequential = true;
    t.starts = {chunksStart};
    t.dataEnd = dataEnd;
    for (std::uint64_t done = 0; done < pointCount; done += chunkSize) t.counts.push_back(std::min(chunkSize, pointCount - done));
    return t;
}

}  // namespace

Result<ChunkTable> ReadChunkTable(ByteSource& source, std::uint64_t pointDataOffset, std::uint64_t dataEnd,
                                  const LaszipVlr& vlr, std::uint64_t pointCount, const std::string& name,
                                  const std::function<void(std::string_view)>& warn) {
    const std::string what = name + ": chunk table";
    if (vlr.compressor == Compressor::Pointwise) {
        ChunkTable t;
        t.starts = {pointDataOffset, dataEnd};
        t.dataEnd = dataEnd;
        if (pointCount) t.counts = {pointCount};
        else t.starts.pop_back();
        return t;
    }
    if (dataEnd < pointDataOffset + 8) return Fail(name + ": point data of " + Num(dataEnd - pointDataOffset) + " bytes has no room for the chunk table position");
    auto head = source.View(pointDataOffset, 8, name);
    if (!head) return Fail(head.error());
    std::int64_t tableAt = Load<std::int64_t>(head->data());
    const std::uint64_t chunksStart = pointDataOffset + 8;
    const std::uint64_t fileSize = source.Size();
    if (tableAt == -1 && fileSize >= 8) {
        auto tail = source.View(fileSize - 8, 8, name);
        if (!tail) return Fail(tail.error());
        tableAt = Load<std::int64_t>(tail->data());
    }

    // Sequential reading when the table is absent or unusable, if chunks are fixed-size.
    auto fallBack = [&](const std::string& why) -> Result<ChunkTable> {
        if (vlr.VariableChunks()) return Fail(what + " " + why + ", and variable-size chunks cannot be read without it");
        if (warn) warn(what + " " + why + "; reading the chunks in sequence");
        return Sequential(chunksStart, dataEnd, vlr.chunkSize, pointCount);
    };
    if (std::uint64_t(tableAt) == chunksStart && pointCount > 0) return fallBack("is missing (the writer was interrupted)");
    if (tableAt < std::int64_t(chunksStart) || std::uint64_t(tableAt) + 8 > fileSize)
        return fallBack("position " + std::to_string(tableAt) + " lies outside " + Num(chunksStart) + ".." + Num(fileSize - 8));
    auto fixed = source.View(std::uint64_t(tableAt), 8, name);
    if (!fixed) return Fail(fixed.error());
    const std::uint32_t version = Load<std::uint32_t>(fixed->data());
    const std::uint32_t chunks = Load<std::uint32_t>(fixed->data() + 4);
    if (version != 0) return fallBack("has unknown version " + Num(version));
    // Every chunk holds at least one byte, so the count is bounded by the bytes before the table.
    const std::uint64_t chunkBytes = std::uint64_t(tableAt) - chunksStart;
    if (chunks > chunkBytes) return fallBack("lists " + Num(chunks) + " chunks in " + Num(chunkBytes) + " bytes");

    auto coded = source.View(std::uint64_t(tableAt) + 8, std::size_t(fileSize - std::uint64_t(tableAt) - 8), name);
    if (!coded) return Fail(coded.error());
    ArithmeticDecoder dec(*coded);
    IntegerCompressor ic(32, 2);
    ic.Init();
    ChunkTable t;
    t.dataEnd = std::uint64_t(tableAt);
    t.starts.reserve(std::size_t(chunks) + 1);
    t.counts.reserve(chunks);
    t.starts.push_back(chunksStart);
    std::uint32_t lastCount = 0, lastSize = 0;
    std::uint64_t total = 0;
    for (std::uint32_t k = 0; k < chunks; ++k) {
        std::uint64_t count = vlr.chunkSize;
        if (vlr.VariableChunks()) count = lastCount = std::uint32_t(ic.Decompress(dec, std::int32_t(lastCount), 0));
        lastSize = std::uint32_t(ic.Decompress(dec, std::int32_t(lastSize), 1));
        if (dec.Failed() || dec.Overrun()) return fallBack("is corrupt (its coded sizes end early)");
        const std::uint64_t start = t.starts.back() + lastSize;
        if (lastSize == 0 || start > t.dataEnd)
            return Fail(what + ": chunk " + Num(k) + " of " + Num(chunks) + " (" + Num(lastSize) + " bytes from " +
                        Num(t.starts.back()) + ") ends " + (lastSize == 0 ? "where it starts" : "past the chunk table at " + Num(t.dataEnd)));
        t.starts.push_back(start);
        if (!vlr.VariableChunks()) count = std::min<std::uint64_t>(count, pointCount - std::min(total, pointCount));
        t.counts.push_back(count);
        total += count;
    }
    if (!vlr.VariableChunks() && chunks != (pointCount + vlr.chunkSize - 1) / vlr.chunkSize)
        return Fail(what + ": " + Num(chunks) + " chunks of " + Num(vlr.chunkSize) + " points do not fit the header's " +
                    Num(pointCount) + " points");
    if (total != pointCount)
        return Fail(what + ": " + Num(chunks) + " chunks hold " + Num(total) + " points, header says " + Num(pointCount));
    return t;
}

std::vector<std::uint8_t> EncodeChunkTable(std::span<const std::uint64_t> sizes, std::span<const std::uint64_t> counts, bool variable) {
    std::vector<std::uint8_t> out(8, 0);
    const auto chunks = std::uint32_t(sizes.size());
    std::memcpy(out.data() + 4, &chunks, 4);
    ArithmeticEncoder enc(out);
    IntegerCompressor ic(32, 2);
    ic.Init();
    std::int32_t lastCount = 0, lastSize = 0;
    for (std::size_t k = 0; k < sizes.size(); ++k) {
        if (variable) {
            ic.Compress(enc, lastCount, std::int32_t(counts[k]), 0);
            lastCount = std::int32_t(counts[k]);
        }
        ic.Compress(enc, lastSize, std::int32_t(sizes[k]), 1);
        lastSize = std::int32_t(sizes[k]);
    }
    enc.Done();
    return out;
}

}  // namespace lucent::io::laz
