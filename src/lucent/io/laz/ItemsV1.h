#pragma once
// Item version 1 of POINT10, GPSTIME11, RGB12 and BYTE, as LASzip 1.0-1.x wrote them
// (compressor 1, one stream for the whole file). Read only: Lucent writes version 2.
// Simpler predictors than version 2: x and y from the median of the last three
// differences, the other fields against the previous point's through integer coders.
#include <array>
#include <memory>
#include <vector>

#include "lucent/io/laz/IntegerCompressor.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

// The version-1 items never encode; the registry offers them to decoders only.
class ReadOnlyItem : public PointwiseItem {
public:
    void Encode(ArithmeticEncoder&, const std::uint8_t*) final;
};

class Point10V1 final : public ReadOnlyItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;

private:
    std::array<std::uint8_t, 20> last_{};
    std::array<std::int32_t, 3> xDiff_{}, yDiff_{};
    unsigned next_ = 0;  // the slot the next differences go to
    IntegerCompressor dx_{32}, dy_{32, 20}, z_{32, 20}, intensity_{16}, scanAngleRank_{8, 2}, pointSourceId_{16};
    SymbolModel changedValues_{64};
    std::array<std::unique_ptr<SymbolModel>, 256> bitByte_, classification_, userData_;
};

class GpsTime11V1 final : public ReadOnlyItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;

private:
    std::uint64_t lastTime_ = 0;
    std::int32_t lastDiff_ = 0;
    int extremeCount_ = 0;
    SymbolModel multi_{512}, zeroDiff_{3};
    IntegerCompressor time_{32, 6};
};

class Rgb12V1 final : public ReadOnlyItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;

private:
    std::array<std::uint8_t, 6> last_{};
    SymbolModel byteUsed_{64};
    IntegerCompressor rgb_{8, 6};
};

class ByteV1 final : public ReadOnlyItem {
public:
    explicit ByteV1(std::size_t count) : last_(count), bytes_(8, unsigned(count)) {}
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;

private:
    std::vector<std::uint8_t> last_;
    IntegerCompressor bytes_;
};

}  // namespace lucent::io::laz
