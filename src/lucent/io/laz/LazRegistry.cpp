#include "lucent/io/laz/LazRegistry.h"

#include "lucent/io/laz/ByteV2.h"
#include "lucent/io/laz/GpsTime11V2.h"
#include "lucent/io/laz/ItemsV1.h"
#include "lucent/io/laz/LayeredChunkCodec.h"
#include "lucent/io/laz/Point10V2.h"
#include "lucent/io/laz/PointwiseChunkCodec.h"
#include "lucent/io/laz/Rgb12V2.h"

namespace lucent::io::laz {
namespace {

// Pointwise items: (type, version) -> codec. The item's size is passed for BYTE.
// Version 1 (LASzip 1.x) is read only.
struct PointwiseItemRow {
    ItemType type;
    std::uint16_t version;
    std::uint16_t size;  // 0: any size (BYTE)
    std::unique_ptr<PointwiseItem> (*make)(std::size_t size);
};
template <class Item>
std::unique_ptr<PointwiseItem> Make(std::size_t) {
    return std::make_unique<Item>();
}
constexpr PointwiseItemRow kPointwiseItems[] = {
    {ItemType::Point10, 1, 20, Make<Point10V1>},
    {ItemType::GpsTime11, 1, 8, Make<GpsTime11V1>},
    {ItemType::Rgb12, 1, 6, Make<Rgb12V1>},
    {ItemType::Byte, 1, 0, [](std::size_t n) -> std::unique_ptr<PointwiseItem> { return std::make_unique<ByteV1>(n); }},
    {ItemType::Point10, 2, 20, Make<Point10V2>},
    {ItemType::GpsTime11, 2, 8, Make<GpsTime11V2>},
    {ItemType::Rgb12, 2, 6, Make<Rgb12V2>},
    {ItemType::Byte, 2, 0, [](std::size_t n) -> std::unique_ptr<PointwiseItem> { return std::make_unique<ByteV2>(n); }},
};

Result<PointwiseItems> MakePointwiseItems(const LaszipVlr& vlr, const std::string& name, bool encoding) {
    PointwiseItems items;
    for (const LaszipItem& item : vlr.items) {
        auto codec = encoding && item.version == 1 ? nullptr : MakePointwiseItem(item);
        if (!codec)
            return Fail(name + ": LASzip VLR: item " + ItemName(item.type) + " version " + std::to_string(item.version) +
                        " of " + std::to_string(item.size) + " bytes is not supported by the pointwise compressor");
        items.offsets.push_back(items.recordLength);
        items.recordLength += item.size;
        items.codecs.push_back(std::move(codec));
    }
    return items;
}

Result<std::unique_ptr<ChunkDecoder>> MakePointwiseDecoder(const LaszipVlr& vlr, const ChunkRequest&, const std::string& name) {
    auto items = MakePointwiseItems(vlr, name, false);
    if (!items) return Fail(items.error());
    return std::unique_ptr<ChunkDecoder>(std::make_unique<PointwiseChunkDecoder>(std::move(*items)));
}

Result<std::unique_ptr<ChunkEncoder>> MakePointwiseEncoder(const LaszipVlr& vlr, const std::string& name) {
    auto items = MakePointwiseItems(vlr, name, true);
    if (!items) return Fail(items.error());
    return std::unique_ptr<ChunkEncoder>(std::make_unique<PointwiseChunkEncoder>(std::move(*items)));
}

// Compressors: the chunk layout. Compressor 1 is compressor 2 with one chunk; the
// reader hands it the whole point data as that chunk.
struct CompressorRow {
    Compressor compressor;
    Result<std::unique_ptr<ChunkDecoder>> (*makeDecoder)(const LaszipVlr&, const ChunkRequest&, const std::string&);
    Result<std::unique_ptr<ChunkEncoder>> (*makeEncoder)(const LaszipVlr&, const std::string&);
};
constexpr CompressorRow kCompressors[] = {
    {Compressor::Pointwise, MakePointwiseDecoder, MakePointwiseEncoder},
    {Compressor::PointwiseChunked, MakePointwiseDecoder, MakePointwiseEncoder},
    {Compressor::LayeredChunked, MakeLayeredDecoder, MakeLayeredEncoder},
};

const CompressorRow* FindCompressor(Compressor c) {
    for (const auto& row : kCompressors)
        if (row.compressor == c) return &row;
    return nullptr;
}

std::string Unsupported(const LaszipVlr& vlr, const std::string& name) {
    return name + ": LASzip VLR: compressor " + std::to_string(std::uint16_t(vlr.compressor)) + " is not supported";
}

}  // namespace

std::unique_ptr<PointwiseItem> MakePointwiseItem(const LaszipItem& item) {
    for (const auto& row : kPointwiseItems)
        if (row.type == item.type && row.version == item.version && (row.size == 0 ? item.size > 0 : row.size == item.size))
            return row.make(item.size);
    return nullptr;
}

Result<std::unique_ptr<ChunkDecoder>> MakeChunkDecoder(const LaszipVlr& vlr, const ChunkRequest& request, const std::string& name) {
    const CompressorRow* row = FindCompressor(vlr.compressor);
    if (!row || !row->makeDecoder) return Fail(Unsupported(vlr, name));
    return row->makeDecoder(vlr, request, name);
}

Result<std::unique_ptr<ChunkEncoder>> MakeChunkEncoder(const LaszipVlr& vlr, const std::string& name) {
    const CompressorRow* row = FindCompressor(vlr.compressor);
    if (!row || !row->makeEncoder) return Fail(Unsupported(vlr, name));
    return row->makeEncoder(vlr, name);
}

}  // namespace lucent::io::laz
