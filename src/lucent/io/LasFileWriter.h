#pragma once
// Writes a LAS or LAZ file from its parts: a header, VLRs and EVLRs as bytes, and point
// records streamed in. The writer owns the fields that depend on the layout (offset to
// the point data, VLR count, the format byte's compression bit, the EVLR offset); every
// other header byte is the caller's, so a converted file keeps its header as it was.
//
// LAZ: point formats 0-5 with compressor 2 (items version 2), formats 6-10 with
// compressor 3 when the registry has it; chunks of 50,000 points encoded in parallel
// (OpenMP) in batches, written in order, then the chunk table; the chunk table position
// is patched in after. Memory: one batch of records and its compressed chunks (~4 chunks
// per thread, 6.8 MB of format-3 records per thread).
//
// Written atomically (AtomicFile). Not thread safe.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "lucent/io/AtomicFile.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/laz/ChunkCodec.h"
#include "lucent/io/laz/LaszipVlr.h"

namespace lucent::io {

struct LasFileParts {
    std::vector<std::uint8_t> header;             // the whole header (its size field says how long)
    std::vector<std::vector<std::uint8_t>> vlrs;  // each whole: 54-byte VLR header + data; no LASzip VLR
    std::vector<std::uint8_t> evlrs;              // LAS 1.4 EVLRs back to back, whole (60-byte headers + data)
    std::uint32_t evlrCount = 0;
};

constexpr std::uint32_t kLazChunkPoints = 50000;

// A VLR's bytes: its 54-byte header (reserved 0, user id, record id, length, description)
// and data.
std::vector<std::uint8_t> MakeVlr(std::string_view userId, std::uint16_t recordId, std::string_view description,
                                  std::span<const std::uint8_t> data);

class LasFileWriter {
public:
    // `compress`: write LAZ. Errors (unwritable target, a format no LAZ compressor here
    // codes) name the file.
    static Result<LasFileWriter> Create(const std::filesystem::path& path, LasFileParts parts, bool compress,
                                        const WriteOptions& options);

    LasFileWriter(LasFileWriter&&) noexcept;
    LasFileWriter& operator=(LasFileWriter&&) noexcept;
    ~LasFileWriter();

    // `count` records of the header's record length, back to back.
    Result<void> Append(const std::uint8_t* records, std::size_t count);
    // Replaces header bytes already written (a field known only once every record was
    // appended: the per-return counts); not the fields this writer owns.
    Result<void> RewriteHeader(std::size_t offset, std::span<const std::uint8_t> bytes);
    // Writes what is pending, the chunk table and EVLRs, and commits the file.
    Result<void> Finish();

private:
    LasFileWriter() = default;
    Result<void> EncodePending();

    std::string name_;
    std::unique_ptr<AtomicFile> out_;
    LasFileParts parts_;
    bool compress_ = false;
    std::size_t recordLength_ = 0;
    std::uint64_t written_ = 0;  // bytes so far
    std::uint64_t chunkTablePositionAt_ = 0;
    std::vector<std::unique_ptr<laz::ChunkEncoder>> encoders_;  // one per thread
    std::vector<std::uint8_t> pending_;                         // records not yet encoded
    std::size_t batchRecords_ = 0;
    std::vector<std::uint64_t> chunkSizes_, chunkCounts_;
    laz::LaszipVlr vlr_;
};

}  // namespace lucent::io
