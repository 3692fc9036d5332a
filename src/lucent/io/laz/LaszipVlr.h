#pragma once
// The LASzip VLR (user id "laszip encoded", record 22204) that makes a LAS file a LAZ
// file: which compressor, the chunk size and the items each point record is split into.
// Layout (little-endian): u16 compressor, u16 coder, u8 version major, u8 minor, u16
// revision, u32 options, u32 chunk size, i64 number and i64 offset of special EVLRs
// (unused, -1), u16 item count, then per item u16 type, u16 size, u16 version.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lucent/core/Result.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

constexpr std::uint16_t kLaszipRecordId = 22204;
constexpr const char* kLaszipUserId = "laszip encoded";
// A chunk size of all ones: chunks of varying point counts, given by the chunk table.
constexpr std::uint32_t kVariableChunkSize = 0xFFFFFFFFu;

enum class Compressor : std::uint16_t { None = 0, Pointwise = 1, PointwiseChunked = 2, LayeredChunked = 3 };

struct LaszipItem {
    ItemType type = ItemType::Byte;
    std::uint16_t size = 0;
    std::uint16_t version = 0;
};

struct LaszipVlr {
    Compressor compressor = Compressor::PointwiseChunked;
    std::uint16_t coder = 0;  // 0: the arithmetic coder, the only one defined
    std::uint8_t versionMajor = 2, versionMinor = 2;
    std::uint16_t versionRevision = 0;
    std::uint32_t options = 0;
    std::uint32_t chunkSize = 50000;
    std::int64_t specialEvlrCount = -1, specialEvlrOffset = -1;
    std::vector<LaszipItem> items;

    bool VariableChunks() const { return chunkSize == kVariableChunkSize; }
    std::size_t RecordLength() const;
};

// Parses and checks the record's own consistency; `name` prefixes errors.
Result<LaszipVlr> ParseLaszipVlr(std::span<const std::uint8_t> data, const std::string& name);

// Checks the VLR against the LAS header: the items must add up to the record length and
// fit the point format (POINT10 first for formats 0-5, POINT14 for 6-10, ...).
Result<void> CheckAgainstHeader(const LaszipVlr& vlr, int pointFormat, std::size_t recordLength, const std::string& name);

std::vector<std::uint8_t> SerializeLaszipVlr(const LaszipVlr& vlr);

// The items LASzip writes for a point format with `extraBytes` extra bytes per record,
// with item version `version` (2 for formats 0-5, 3 for 6-10).
std::vector<LaszipItem> ItemsFor(int pointFormat, std::size_t extraBytes, std::uint16_t version);

// "POINT10", "GPSTIME11", ..., or "type N" for unknown types.
std::string ItemName(ItemType type);
// One line for `lucent info`: "compressor 2 (pointwise chunked), coder 0, version 2.2r0,
// options 0x00000000, chunk size 50000, items POINT10/20B/v2 GPSTIME11/8B/v2".
std::string Describe(const LaszipVlr& vlr);

}  // namespace lucent::io::laz
