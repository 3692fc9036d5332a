#pragma once
// Compressor 3 (layered chunked, LAS 1.4 point formats 6-10): one chunk is
//   the first record, raw | u32 point count | u32 byte size of every layer of every item,
//   in item order | the layers' bytes, in the same order.
// Each layer is its own arithmetic-coded stream; a size of 0 means the field never
// changes in the chunk. Decoding reads only the layers the request wants (LASzip's
// selective decompression); fields of skipped layers are zero in every record.
//
// Items: POINT14, RGB14, RGBNIR14, BYTE14 (version 3). WAVEPACKET14 (formats 9, 10) is
// not decoded: its 29 bytes are zero in every record and WavePacketsSkipped() says so.
//
// Points are decoded item by item over blocks of kBlock points, so there is one virtual
// call per item per block and `out` grows a block at a time (a chunk whose count lies
// stops growing when its layers run out). Memory: the items' models (about 1.3 MB for
// POINT14's four scanner channels, made as channels appear) plus the records.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lucent/core/Result.h"
#include "lucent/io/laz/ChunkCodec.h"
#include "lucent/io/laz/LaszipVlr.h"
#include "lucent/io/laz/LayeredItem.h"

namespace lucent::io::laz {

class LayeredChunkCodec final : public ChunkDecoder, public ChunkEncoder {
public:
    // Fails for an item list that is not POINT14 first, then RGB14/RGBNIR14/BYTE14/
    // WAVEPACKET14, all version 3, or whose sizes are wrong.
    static Result<std::unique_ptr<LayeredChunkCodec>> Make(std::span<const LaszipItem> items, const ChunkRequest& request);
    ~LayeredChunkCodec() override;

    Result<std::size_t> Decode(std::span<const std::uint8_t> bytes, std::size_t count,
                               std::vector<std::uint8_t>& out) override;
    void Encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) override;

    bool WavePacketsSkipped() const { return wavePackets_; }
    std::size_t RecordLength() const { return recordLength_; }

    static constexpr std::size_t kBlock = 4096;

private:
    LayeredChunkCodec() = default;

    std::vector<std::unique_ptr<LayeredItem>> items_;
    std::unique_ptr<bool[]> skip_;  // per layer of all items: not wanted
    std::size_t recordLength_ = 0, layerCount_ = 0;
    bool wavePackets_ = false;
    std::vector<std::span<const std::uint8_t>> layerBytes_;         // decoding, per layer
    std::vector<std::vector<std::uint8_t>> encodedLayers_;          // encoding, per layer
};

// The registry's factories for compressor 3 (LazRegistry.cpp); `name` prefixes errors.
Result<std::unique_ptr<ChunkDecoder>> MakeLayeredDecoder(const LaszipVlr& vlr, const ChunkRequest& request,
                                                         const std::string& name);
Result<std::unique_ptr<ChunkEncoder>> MakeLayeredEncoder(const LaszipVlr& vlr, const std::string& name);

}  // namespace lucent::io::laz
