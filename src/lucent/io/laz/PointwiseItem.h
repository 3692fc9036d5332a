#pragma once
// One item of a pointwise LAZ record (compressors 1 and 2): POINT10, GPSTIME11, RGB12 or
// BYTE, coded against the same item of the previous point. An item codec holds that
// previous item and its models; it is made once per thread and re-initialised at the
// start of every chunk from the chunk's first point, which is stored raw.
//
// One virtual call per item per point: a point costs ~100 ns to code, the call ~1-2.
#include <cstdint>
#include <memory>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"

namespace lucent::io::laz {

class PointwiseItem {
public:
    virtual ~PointwiseItem() = default;
    // Starts a chunk whose first point holds `first` (the item's bytes, stored raw).
    virtual void Init(const std::uint8_t* first) = 0;
    // The item of the next point, written to `item`.
    virtual void Decode(ArithmeticDecoder& dec, std::uint8_t* item) = 0;
    // Codes `item` as the next point's.
    virtual void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) = 0;
};

// LASzip's item types (the LASzip VLR's item records).
enum class ItemType : std::uint16_t {
    Byte = 0,
    Point10 = 6,
    GpsTime11 = 7,
    Rgb12 = 8,
    WavePacket13 = 9,
    Point14 = 10,
    Rgb14 = 11,
    RgbNir14 = 12,
    WavePacket14 = 13,
    Byte14 = 14,
};

// Helpers the items share: LASzip's byte fold (wrap into 0..255) and clamp.
inline std::uint8_t FoldByte(int v) { return std::uint8_t(v); }
inline int ClampByte(int v) { return v <= 0 ? 0 : v >= 255 ? 255 : v; }

}  // namespace lucent::io::laz
