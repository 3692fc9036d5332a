#pragma once
// One item of a layered LAZ chunk (compressor 3, LAS 1.4): POINT14, RGB14, RGBNIR14,
// BYTE14 (item version 3). Each item codes its fields into one or more layers, each
// layer its own arithmetic-coded byte stream, so a reader can skip the layers of fields
// it does not need (LASzip's selective decompression). Every item keeps four contexts,
// one per scanner channel; POINT14 codes the channel, the others follow it.
//
// A chunk is coded item by item over blocks of points (POINT14 for the block, then RGB
// for the block, ...), not point by point: one virtual call per item per block, and the
// models of one item stay in cache while it runs. The items after POINT14 read each
// point's channel from the POINT14 bytes already decoded into the record.
//
// An item object is made once per thread and reused for every chunk. Not thread safe.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"

namespace lucent::io::laz {

class LayeredItem {
public:
    virtual ~LayeredItem() = default;

    // Layers in the chunk, in file order (POINT14: 9, RGB14: 1, RGBNIR14: 2, BYTE14: one
    // per byte).
    virtual std::size_t LayerCount() const = 0;

    // Starts decoding a chunk whose first record is `first` (this item's bytes at
    // `first + offset`, stored raw); `layers[i]` are layer i's bytes (empty: the field
    // never changes in this chunk). Layers the caller skips come as empty spans with
    // skip[i] set: their fields are zeroed in `first` and stay zero in every record.
    virtual void StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                             std::span<const bool> skip) = 0;
    // Decodes this item of `count` records starting at `records`, `stride` bytes apart.
    virtual void DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) = 0;
    // A layer's stream was corrupt or ran past its end.
    virtual bool Failed() const = 0;

    // Starts encoding a chunk with first record `first` (written raw by the caller).
    virtual void StartEncode(const std::uint8_t* first) = 0;
    virtual void EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) = 0;
    // Ends the chunk: layer i's bytes go to layers[i] (cleared first; left empty when the
    // field never changed, as LASzip writes it).
    virtual void FinishEncode(std::span<std::vector<std::uint8_t>> layers) = 0;
};

}  // namespace lucent::io::laz
