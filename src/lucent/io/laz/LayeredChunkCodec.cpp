#include "lucent/io/laz/LayeredChunkCodec.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "lucent/io/ByteReader.h"
#include "lucent/io/laz/Byte14V3.h"
#include "lucent/io/laz/Point14V3.h"
#include "lucent/io/laz/Rgb14V3.h"

namespace lucent::io::laz {
namespace {

// WAVEPACKET14: its layer is skipped and its bytes are zero.
class WavePacketSkipped final : public LayeredItem {
public:
    explicit WavePacketSkipped(std::size_t offset) : offset_(offset) {}
    std::size_t LayerCount() const override { return 1; }
    void StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>>, std::span<const bool>) override {
        std::memset(first + offset_, 0, kSize);
    }
    void DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) override {
        for (std::size_t i = 0; i < count; ++i) std::memset(records + i * stride + offset_, 0, kSize);
    }
    bool Failed() const override { return false; }
    // Never asked to encode: formats 9 and 10 are not written.
    void StartEncode(const std::uint8_t*) override {}
    void EncodeBlock(const std::uint8_t*, std::size_t, std::size_t) override {}
    void FinishEncode(std::span<std::vector<std::uint8_t>> layers) override { layers[0].clear(); }

    static constexpr std::size_t kSize = 29;

private:
    std::size_t offset_;
};

std::string Describe(const LaszipItem& item) {
    return ItemName(item.type) + " (" + std::to_string(item.size) + " bytes, version " + std::to_string(item.version) + ")";
}

}  // namespace

LayeredChunkCodec::~LayeredChunkCodec() = default;

Result<std::unique_ptr<LayeredChunkCodec>> LayeredChunkCodec::Make(std::span<const LaszipItem> items,
                                                                   const ChunkRequest& request) {
    std::unique_ptr<LayeredChunkCodec> codec(new LayeredChunkCodec());
    if (items.empty() || items[0].type != ItemType::Point14)
        return Fail("LASzip VLR: layered chunks must start with a POINT14 item");
    std::size_t offset = 0;
    std::vector<char> skips;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const LaszipItem& item = items[i];
        if (item.version != 3) return Fail("LASzip VLR: item " + Describe(item) + " is not supported in layered chunks (version 3 only)");
        if (i > 0 && item.type == ItemType::Point14) return Fail("LASzip VLR: a second POINT14 item");
        std::unique_ptr<LayeredItem> codecItem;
        std::vector<char> skip;  // per layer of this item
        switch (item.type) {
            case ItemType::Point14:
                if (item.size != Point14Record::kSize) return Fail("LASzip VLR: item " + Describe(item) + " must be 30 bytes");
                codecItem = std::make_unique<Point14V3>();
                skip = {false, !request.z, !request.classification, !request.flags, !request.intensity, !request.scanAngle,
                        !request.userData, !request.pointSource, !request.gpsTime};
                break;
            case ItemType::Rgb14:
            case ItemType::RgbNir14: {
                const bool nir = item.type == ItemType::RgbNir14;
                if (item.size != (nir ? 8 : 6)) return Fail("LASzip VLR: item " + Describe(item) + " has the wrong size");
                codecItem = std::make_unique<Rgb14V3>(offset, nir);
                skip = {!request.rgb};
                if (nir) skip.push_back(!request.nir);
                break;
            }
            case ItemType::Byte14:
                if (item.size == 0) return Fail("LASzip VLR: item " + Describe(item) + " is empty");
                codecItem = std::make_unique<Byte14V3>(offset, item.size);
                skip.assign(item.size, !request.extraBytes);
                break;
            case ItemType::WavePacket14:
                if (item.size != WavePacketSkipped::kSize) return Fail("LASzip VLR: item " + Describe(item) + " must be 29 bytes");
                codecItem = std::make_unique<WavePacketSkipped>(offset);
                skip = {true};
                codec->wavePackets_ = true;
                break;
            default: return Fail("LASzip VLR: item " + Describe(item) + " is not supported in layered chunks");
        }
        offset += item.size;
        codec->layerCount_ += codecItem->LayerCount();
        codec->items_.push_back(std::move(codecItem));
        skips.insert(skips.end(), skip.begin(), skip.end());
    }
    codec->skip_ = std::make_unique<bool[]>(skips.size());
    for (std::size_t i = 0; i < skips.size(); ++i) codec->skip_[i] = skips[i] != 0;
    codec->recordLength_ = offset;
    codec->layerBytes_.resize(codec->layerCount_);
    codec->encodedLayers_.resize(codec->layerCount_);
    return codec;
}

Result<std::size_t> LayeredChunkCodec::Decode(std::span<const std::uint8_t> bytes, std::size_t count,
                                              std::vector<std::uint8_t>& out) {
    out.clear();
    if (count == 0) return std::size_t(0);
    const std::size_t n = recordLength_;
    const std::size_t header = n + 4 + 4 * layerCount_;
    if (bytes.size() < header) return Fail("truncated before its layer sizes");
    const std::uint32_t stated = Load<std::uint32_t>(bytes.data() + n);
    if (stated != count)
        return Fail("holds " + std::to_string(stated) + " points, the chunk table says " + std::to_string(count));
    // The layers follow the sizes back to back; each must lie inside the chunk.
    std::size_t at = header;
    for (std::size_t i = 0; i < layerCount_; ++i) {
        const std::uint32_t size = Load<std::uint32_t>(bytes.data() + n + 4 + 4 * i);
        if (size > bytes.size() - at)
            return Fail("layer " + std::to_string(i) + " of " + std::to_string(size) + " bytes runs past the chunk's end");
        layerBytes_[i] = bytes.subspan(at, size);
        at += size;
    }
    out.assign(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
    std::size_t layer = 0;
    for (auto& item : items_) {
        const std::size_t layers = item->LayerCount();
        item->StartDecode(out.data(), std::span(layerBytes_).subspan(layer, layers), std::span(skip_.get() + layer, layers));
        layer += layers;
    }
    for (std::size_t done = 1; done < count;) {
        const std::size_t block = std::min(kBlock, count - done);
        out.resize((done + block) * n);
        std::uint8_t* records = out.data() + done * n;
        for (auto& item : items_) {
            item->DecodeBlock(records, block, n);
            if (item->Failed()) return Fail("corrupt or truncated layers after " + std::to_string(done) + " of " + std::to_string(count) + " points");
        }
        done += block;
    }
    return at;
}

void LayeredChunkCodec::Encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) {
    if (count == 0) return;
    const std::size_t n = recordLength_;
    out.insert(out.end(), records, records + n);
    for (auto& item : items_) item->StartEncode(records);
    for (std::size_t done = 1; done < count; done += kBlock) {
        const std::size_t block = std::min(kBlock, count - done);
        for (auto& item : items_) item->EncodeBlock(records + done * n, block, n);
    }
    std::size_t layer = 0;
    for (auto& item : items_) {
        item->FinishEncode(std::span(encodedLayers_).subspan(layer, item->LayerCount()));
        layer += item->LayerCount();
    }
    auto put32 = [&](std::uint32_t v) {
        const std::uint8_t b[4] = {std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16), std::uint8_t(v >> 24)};
        out.insert(out.end(), b, b + 4);
    };
    put32(std::uint32_t(count));
    for (const auto& l : encodedLayers_) put32(std::uint32_t(l.size()));
    for (const auto& l : encodedLayers_) out.insert(out.end(), l.begin(), l.end());
}

Result<std::unique_ptr<ChunkDecoder>> MakeLayeredDecoder(const LaszipVlr& vlr, const ChunkRequest& request,
                                                         const std::string& name) {
    auto codec = LayeredChunkCodec::Make(vlr.items, request);
    if (!codec) return Fail(name + ": " + codec.error());
    return std::unique_ptr<ChunkDecoder>(std::move(*codec));
}

Result<std::unique_ptr<ChunkEncoder>> MakeLayeredEncoder(const LaszipVlr& vlr, const std::string& name) {
    for (const LaszipItem& item : vlr.items)
        if (item.type == ItemType::WavePacket14)
            return Fail(name + ": point formats 9 and 10 (waveform packets) cannot be written as LAZ");
    auto codec = LayeredChunkCodec::Make(vlr.items, {});
    if (!codec) return Fail(name + ": " + codec.error());
    return std::unique_ptr<ChunkEncoder>(std::move(*codec));
}

}  // namespace lucent::io::laz
