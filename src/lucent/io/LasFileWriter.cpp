#include "lucent/io/LasFileWriter.h"

#include <algorithm>
#include <cstring>

#include <omp.h>

#include "lucent/io/ByteReader.h"
#include "lucent/io/LasFormat.h"
#include "lucent/io/laz/ChunkTable.h"
#include "lucent/io/laz/LazRegistry.h"

namespace lucent::io {
namespace {

template <class T>
void PutAt(std::vector<std::uint8_t>& bytes, std::size_t at, T v) {
    std::memcpy(bytes.data() + at, &v, sizeof(T));
}

Result<void> WriteBytes(AtomicFile& out, std::span<const std::uint8_t> bytes, std::uint64_t& written) {
    written += bytes.size();
    return out.Write(std::as_bytes(bytes));
}

}  // namespace

std::vector<std::uint8_t> MakeVlr(std::string_view userId, std::uint16_t recordId, std::string_view description,
                                  std::span<const std::uint8_t> data) {
    std::vector<std::uint8_t> v(54 + data.size(), 0);
    std::memcpy(v.data() + 2, userId.data(), std::min<std::size_t>(userId.size(), 16));
    PutAt<std::uint16_t>(v, 18, recordId);
    PutAt<std::uint16_t>(v, 20, std::uint16_t(data.size()));
    std::memcpy(v.data() + 22, description.data(), std::min<std::size_t>(description.size(), 32));
    if (!data.empty()) std::memcpy(v.data() + 54, data.data(), data.size());
    return v;
}

LasFileWriter::LasFileWriter(LasFileWriter&&) noexcept = default;
LasFileWriter& LasFileWriter::operator=(LasFileWriter&&) noexcept = default;
LasFileWriter::~LasFileWriter() = default;

Result<LasFileWriter> LasFileWriter::Create(const std::filesystem::path& path, LasFileParts parts, bool compress,
                                            const WriteOptions& options) {
    (void)options;
    LasFileWriter w;
    w.name_ = path.string();
    w.compress_ = compress;
    std::vector<std::uint8_t>& h = parts.header;
    LUCENT_CHECK(h.size() >= 227);
    const int format = h[104] & 0x3F;
    w.recordLength_ = Load<std::uint16_t>(h.data() + 105);
    const bool v14 = h[25] >= 4 && h.size() >= 375;

    if (compress) {
        const LasLayout layout = LasLayout::For(format);
        const std::size_t extra = w.recordLength_ - std::min(w.recordLength_, layout.size);
        laz::LaszipVlr& vlr = w.vlr_;
        vlr.compressor = format <= 5 ? laz::Compressor::PointwiseChunked : laz::Compressor::LayeredChunked;
        vlr.versionMajor = 3, vlr.versionMinor = 4, vlr.versionRevision = 3;
        vlr.chunkSize = kLazChunkPoints;
        vlr.items = laz::ItemsFor(format, extra, format <= 5 ? 2 : 3);
        LUCENT_TRY(laz::CheckAgainstHeader(vlr, format, w.recordLength_, w.name_));
        const int threads = std::max(1, omp_get_max_threads());
        for (int t = 0; t < threads; ++t) {
            auto encoder = laz::MakeChunkEncoder(vlr, w.name_);
            if (!encoder) return Fail(encoder.error());
            w.encoders_.push_back(std::move(*encoder));
        }
        w.batchRecords_ = std::size_t(kLazChunkPoints) * std::size_t(4 * threads);
        const std::vector<std::uint8_t> data = laz::SerializeLaszipVlr(vlr);
        parts.vlrs.push_back(MakeVlr(laz::kLaszipUserId, laz::kLaszipRecordId, "lucent LAZ", data));
    } else {
        w.batchRecords_ = BlockRecords(w.recordLength_);
    }

    std::uint64_t pointData = h.size();
    for (const auto& v : parts.vlrs) pointData += v.size();
    if (pointData > 0xFFFFFFFFu) return Fail(w.name_ + ": VLRs of " + std::to_string(pointData) + " bytes do not fit a LAS header");
    PutAt<std::uint32_t>(h, 96, std::uint32_t(pointData));
    PutAt<std::uint32_t>(h, 100, std::uint32_t(parts.vlrs.size()));
    h[104] = std::uint8_t(format | (compress ? 0x80 : 0));
    if (v14) {
        PutAt<std::uint64_t>(h, 235, 0);
        PutAt<std::uint32_t>(h, 243, 0);
    }

    auto out = AtomicFile::Create(path);
    if (!out) return Fail(out.error());
    w.out_ = std::make_unique<AtomicFile>(std::move(*out));
    LUCENT_TRY(WriteBytes(*w.out_, h, w.written_));
    for (const auto& v : parts.vlrs) LUCENT_TRY(WriteBytes(*w.out_, v, w.written_));
    if (compress) {
        w.chunkTablePositionAt_ = w.written_;
        const std::uint8_t placeholder[8] = {};
        LUCENT_TRY(WriteBytes(*w.out_, placeholder, w.written_));
    }
    w.parts_ = std::move(parts);
    return w;
}

Result<void> LasFileWriter::Append(const std::uint8_t* records, std::size_t count) {
    if (!compress_) return WriteBytes(*out_, {records, count * recordLength_}, written_);
    const std::size_t batchBytes = batchRecords_ * recordLength_;
    std::size_t bytes = count * recordLength_;
    while (bytes > 0) {
        const std::size_t take = std::min(bytes, batchBytes - pending_.size());
        pending_.insert(pending_.end(), records, records + take);
        records += take;
        bytes -= take;
        if (pending_.size() == batchBytes) LUCENT_TRY(EncodePending());
    }
    return {};
}

Result<void> LasFileWriter::EncodePending() {
    const std::size_t records = pending_.size() / recordLength_;
    const std::size_t chunks = (records + kLazChunkPoints - 1) / kLazChunkPoints;
    std::vector<std::vector<std::uint8_t>> encoded(chunks);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t kk = 0; kk < std::int64_t(chunks); ++kk) {
        const auto k = std::size_t(kk);
        const std::size_t first = k * kLazChunkPoints, count = std::min<std::size_t>(kLazChunkPoints, records - first);
        encoders_[std::size_t(omp_get_thread_num())]->Encode(pending_.data() + first * recordLength_, count, encoded[k]);
    }
    for (std::size_t k = 0; k < chunks; ++k) {
        chunkSizes_.push_back(encoded[k].size());
        chunkCounts_.push_back(std::min<std::size_t>(kLazChunkPoints, records - k * kLazChunkPoints));
        LUCENT_TRY(WriteBytes(*out_, encoded[k], written_));
    }
    pending_.clear();
    return {};
}

Result<void> LasFileWriter::RewriteHeader(std::size_t offset, std::span<const std::uint8_t> bytes) {
    LUCENT_CHECK(offset + bytes.size() <= parts_.header.size());
    std::copy(bytes.begin(), bytes.end(), parts_.header.begin() + std::ptrdiff_t(offset));
    return out_->WriteAt(offset, std::as_bytes(bytes));
}

Result<void> LasFileWriter::Finish() {
    std::vector<std::uint8_t>& h = parts_.header;
    if (compress_) {
        LUCENT_TRY(EncodePending());
        const std::uint64_t tableAt = written_;
        LUCENT_TRY(WriteBytes(*out_, laz::EncodeChunkTable(chunkSizes_, chunkCounts_, false), written_));
        LUCENT_TRY(out_->WriteAt(chunkTablePositionAt_, std::as_bytes(std::span(&tableAt, 1))));
    }
    if (parts_.evlrCount > 0 && h[25] >= 4 && h.size() >= 375) {
        const std::uint64_t evlrAt = written_;
        LUCENT_TRY(WriteBytes(*out_, parts_.evlrs, written_));
        PutAt<std::uint64_t>(h, 235, evlrAt);
        PutAt<std::uint32_t>(h, 243, parts_.evlrCount);
        LUCENT_TRY(out_->WriteAt(235, std::as_bytes(std::span(h.data() + 235, 12))));
    }
    return out_->Commit();
}

}  // namespace lucent::io
