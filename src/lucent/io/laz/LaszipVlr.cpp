#include "lucent/io/laz/LaszipVlr.h"

#include <cstdio>
#include <cstring>

#include "lucent/io/ByteReader.h"

namespace lucent::io::laz {
namespace {

constexpr std::size_t kFixedBytes = 34;
constexpr std::size_t kItemBytes = 6;

std::string Num(std::uint64_t v) { return std::to_string(v); }

std::string CompressorName(Compressor c) {
    switch (c) {
        case Compressor::None: return "none";
        case Compressor::Pointwise: return "pointwise";
        case Compressor::PointwiseChunked: return "pointwise chunked";
        case Compressor::LayeredChunked: return "layered chunked";
    }
    return "unknown";
}

template <class T>
void Put(std::vector<std::uint8_t>& out, T v) {
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
}

}  // namespace

std::size_t LaszipVlr::RecordLength() const {
    std::size_t n = 0;
    for (const auto& item : items) n += item.size;
    return n;
}

std::string ItemName(ItemType type) {
    switch (type) {
        case ItemType::Byte: return "BYTE";
        case ItemType::Point10: return "POINT10";
        case ItemType::GpsTime11: return "GPSTIME11";
        case ItemType::Rgb12: return "RGB12";
        case ItemType::WavePacket13: return "WAVEPACKET13";
        case ItemType::Point14: return "POINT14";
        case ItemType::Rgb14: return "RGB14";
        case ItemType::RgbNir14: return "RGBNIR14";
        case ItemType::WavePacket14: return "WAVEPACKET14";
        case ItemType::Byte14: return "BYTE14";
    }
    return "type " + Num(std::uint16_t(type));
}

Result<LaszipVlr> ParseLaszipVlr(std::span<const std::uint8_t> data, const std::string& name) {
    const std::string what = name + ": LASzip VLR";
    if (data.size() < kFixedBytes)
        return Fail(what + " is " + Num(data.size()) + " bytes, needs at least " + Num(kFixedBytes));
    const std::uint8_t* p = data.data();
    LaszipVlr vlr;
    const std::uint16_t compressor = Load<std::uint16_t>(p);
    if (compressor > 3) return Fail(what + ": unknown compressor " + Num(compressor));
    vlr.compressor = Compressor(compressor);
    vlr.coder = Load<std::uint16_t>(p + 2);
    if (vlr.coder != 0) return Fail(what + ": unknown coder " + Num(vlr.coder) + " (only 0, arithmetic, is defined)");
    vlr.versionMajor = p[4];
    vlr.versionMinor = p[5];
    vlr.versionRevision = Load<std::uint16_t>(p + 6);
    vlr.options = Load<std::uint32_t>(p + 8);
    vlr.chunkSize = Load<std::uint32_t>(p + 12);
    vlr.specialEvlrCount = Load<std::int64_t>(p + 16);
    vlr.specialEvlrOffset = Load<std::int64_t>(p + 24);
    const std::size_t count = Load<std::uint16_t>(p + 32);
    if (data.size() < kFixedBytes + count * kItemBytes)
        return Fail(what + " lists " + Num(count) + " items but has room for " +
                    Num((data.size() - kFixedBytes) / kItemBytes));
    if (count == 0) return Fail(what + " lists no items");
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* q = p + kFixedBytes + i * kItemBytes;
        vlr.items.push_back({ItemType(Load<std::uint16_t>(q)), Load<std::uint16_t>(q + 2), Load<std::uint16_t>(q + 4)});
    }
    if (vlr.compressor == Compressor::PointwiseChunked || vlr.compressor == Compressor::LayeredChunked) {
        if (vlr.chunkSize == 0) return Fail(what + ": chunk size 0");
    }
    return vlr;
}

Result<void> CheckAgainstHeader(const LaszipVlr& vlr, int pointFormat, std::size_t recordLength, const std::string& name) {
    const std::string what = name + ": LASzip VLR";
    if (vlr.compressor == Compressor::None) return Fail(what + " says compressor 0 (none) in a compressed file");
    if (vlr.RecordLength() != recordLength)
        return Fail(what + " items add up to " + Num(vlr.RecordLength()) + "-byte records, header says " + Num(recordLength));
    const bool legacy = pointFormat <= 5;
    const ItemType first = vlr.items.front().type;
    if (legacy && first != ItemType::Point10)
        return Fail(what + ": point format " + Num(std::uint64_t(pointFormat)) + " needs POINT10 first, items start with " + ItemName(first));
    if (!legacy && first != ItemType::Point14)
        return Fail(what + ": point format " + Num(std::uint64_t(pointFormat)) + " needs POINT14 first, items start with " + ItemName(first));
    if (!legacy && vlr.compressor != Compressor::LayeredChunked)
        return Fail(what + ": point format " + Num(std::uint64_t(pointFormat)) + " needs compressor 3 (layered chunked), VLR says " + Num(std::uint16_t(vlr.compressor)));
    if (legacy && vlr.compressor == Compressor::LayeredChunked)
        return Fail(what + ": compressor 3 (layered chunked) with point format " + Num(std::uint64_t(pointFormat)) + ", which it does not code");
    return {};
}

std::vector<std::uint8_t> SerializeLaszipVlr(const LaszipVlr& vlr) {
    std::vector<std::uint8_t> out;
    Put<std::uint16_t>(out, std::uint16_t(vlr.compressor));
    Put<std::uint16_t>(out, vlr.coder);
    Put<std::uint8_t>(out, vlr.versionMajor);
    Put<std::uint8_t>(out, vlr.versionMinor);
    Put<std::uint16_t>(out, vlr.versionRevision);
    Put<std::uint32_t>(out, vlr.options);
    Put<std::uint32_t>(out, vlr.chunkSize);
    Put<std::int64_t>(out, vlr.specialEvlrCount);
    Put<std::int64_t>(out, vlr.specialEvlrOffset);
    Put<std::uint16_t>(out, std::uint16_t(vlr.items.size()));
    for (const auto& item : vlr.items) {
        Put<std::uint16_t>(out, std::uint16_t(item.type));
        Put<std::uint16_t>(out, item.size);
        Put<std::uint16_t>(out, item.version);
    }
    return out;
}

std::vector<LaszipItem> ItemsFor(int pointFormat, std::size_t extraBytes, std::uint16_t version) {
    std::vector<LaszipItem> items;
    const bool gps = pointFormat == 1 || pointFormat == 3 || pointFormat == 4 || pointFormat == 5;
    const bool rgb = pointFormat == 2 || pointFormat == 3 || pointFormat == 5;
    if (pointFormat <= 5) {
        items.push_back({ItemType::Point10, 20, version});
        if (gps) items.push_back({ItemType::GpsTime11, 8, version});
        if (rgb) items.push_back({ItemType::Rgb12, 6, version});
        if (pointFormat == 4 || pointFormat == 5) items.push_back({ItemType::WavePacket13, 29, version});
        if (extraBytes) items.push_back({ItemType::Byte, std::uint16_t(extraBytes), version});
    } else {
        items.push_back({ItemType::Point14, 30, version});
        if (pointFormat == 7) items.push_back({ItemType::Rgb14, 6, version});
        if (pointFormat == 8 || pointFormat == 10) items.push_back({ItemType::RgbNir14, 8, version});
        if (pointFormat == 9 || pointFormat == 10) items.push_back({ItemType::WavePacket14, 29, version});
        if (extraBytes) items.push_back({ItemType::Byte14, std::uint16_t(extraBytes), version});
    }
    return items;
}

std::string Describe(const LaszipVlr& vlr) {
    char head[160];
    std::snprintf(head, sizeof head, "compressor %u (%s), coder %u, version %u.%ur%u, options 0x%08X, chunk size ",
                  unsigned(vlr.compressor), CompressorName(vlr.compressor).c_str(), unsigned(vlr.coder),
                  unsigned(vlr.versionMajor), unsigned(vlr.versionMinor), unsigned(vlr.versionRevision), vlr.options);
    std::string s = head;
    s += vlr.VariableChunks() ? std::string("variable") : Num(vlr.chunkSize);
    s += ", items";
    for (const auto& item : vlr.items) {
        s += ' ';
        s += ItemName(item.type);
        s += '/';
        s += Num(item.size);
        s += "B/v";
        s += Num(item.version);
    }
    return s;
}

}  // namespace lucent::io::laz
