#pragma once
// Chunks of compressors 1 and 2: the chunk's first record raw, then one arithmetic-coded
// stream in which every following record's items are coded in turn against the previous
// record's. Compressor 1 is the same with the whole file as one chunk.
#include <memory>
#include <vector>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ChunkCodec.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

// The items of one record in order, with their byte offsets and the record length.
struct PointwiseItems {
    std::vector<std::unique_ptr<PointwiseItem>> codecs;
    std::vector<std::size_t> offsets;
    std::size_t recordLength = 0;
};

class PointwiseChunkDecoder final : public ChunkDecoder {
public:
    explicit PointwiseChunkDecoder(PointwiseItems items) : items_(std::move(items)) {}
    Result<std::size_t> Decode(std::span<const std::uint8_t> bytes, std::size_t count, std::vector<std::uint8_t>& out) override;

private:
    PointwiseItems items_;
    ArithmeticDecoder dec_;
};

class PointwiseChunkEncoder final : public ChunkEncoder {
public:
    explicit PointwiseChunkEncoder(PointwiseItems items) : items_(std::move(items)) {}
    void Encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) override;

private:
    PointwiseItems items_;
};

}  // namespace lucent::io::laz
