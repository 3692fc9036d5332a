#pragma once
// POINT10 item version 2: the 20 standard bytes of point formats 0-5 (x, y, z, intensity,
// return byte, classification, scan angle rank, user data, point source id).
//
// A 6-bit symbol says which of the non-coordinate fields changed. x and y are coded as
// differences from the streaming median of the last five differences of points with the
// same return context (16 contexts from return number and count), z against the last z
// of the same return level; the magnitude of the x difference is the context of y, and
// the mean of both the context of z. Fields that change rarely cost ~0.01 bit.
#include <array>
#include <memory>

#include "lucent/io/laz/IntegerCompressor.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

// The median of the last five values added, kept sorted in two half-updates (LASzip's
// "streaming median": each add shifts the window towards the side the value falls on).
class StreamingMedian5 {
public:
    void Init() {
        values_ = {0, 0, 0, 0, 0};
        high_ = true;
    }
    void Add(std::int32_t v);
    std::int32_t Get() const { return values_[2]; }

private:
    std::array<std::int32_t, 5> values_{};
    bool high_ = true;
};

class Point10V2 final : public PointwiseItem {
public:
    Point10V2();
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

private:
    SymbolModel& ByteModel(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::uint8_t context);

    std::array<std::uint8_t, 20> last_{};
    std::array<StreamingMedian5, 16> xDiffMedian_, yDiffMedian_;
    std::array<std::uint16_t, 16> lastIntensity_{};
    std::array<std::int32_t, 8> lastHeight_{};

    SymbolModel changedValues_{64};
    IntegerCompressor intensity_{16, 4};
    std::array<SymbolModel, 2> scanAngleRank_{SymbolModel(256), SymbolModel(256)};
    IntegerCompressor pointSourceId_{16};
    // Made on first use (most files use a handful of the 256 contexts), reset per chunk.
    std::array<std::unique_ptr<SymbolModel>, 256> bitByte_, classification_, userData_;
    IntegerCompressor dx_{32, 2}, dy_{32, 22}, z_{32, 20};
};

}  // namespace lucent::io::laz
