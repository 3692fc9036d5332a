#pragma once
// POINT14 item version 3: the 30 bytes of LAS 1.4 points (formats 6-10) in nine layers:
//  0 channel, returns, x, y (always decoded)  1 z  2 classification  3 flags
//  4 intensity  5 scan angle  6 user data  7 point source id  8 GPS time.
// Per point a 7-bit mask (in layer 0) says whether the scanner channel, point source,
// GPS time, scan angle and number of returns changed and how the return number did;
// x and y are coded as differences from the streaming median of earlier differences of
// the same return context, z against the last z of the same return level. Each scanner
// channel has its own models and last point; a channel's first point in a chunk starts
// from the last point of the channel before it.
#include <array>
#include <memory>
#include <optional>

#include "lucent/io/laz/GpsTimeCoder.h"
#include "lucent/io/laz/LayeredItem.h"
#include "lucent/io/laz/Point10V2.h"
#include "lucent/io/laz/Point14Record.h"

namespace lucent::io::laz {

class Point14V3 final : public LayeredItem {
public:
    enum Layer { kXy, kZ, kClassification, kFlags, kIntensity, kScanAngle, kUserData, kPointSource, kGpsTime, kLayers };

    Point14V3();
    ~Point14V3() override;

    std::size_t LayerCount() const override { return kLayers; }
    void StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                     std::span<const bool> skip) override;
    void DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) override;
    bool Failed() const override;
    void StartEncode(const std::uint8_t* first) override;
    void EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) override;
    void FinishEncode(std::span<std::vector<std::uint8_t>> layers) override;

private:
    struct Channel;

    // Makes channel c current for a chunk, starting from point `from`.
    Channel& StartChannel(unsigned c, const Point14Record& from);
    void DecodePoint(std::uint8_t* record);
    void EncodePoint(const Point14Record& p);

    std::array<std::unique_ptr<Channel>, 4> channels_;  // made on first use
    std::array<bool, 4> used_{};                         // started in the current chunk
    unsigned current_ = 0;
    std::array<ArithmeticDecoder, kLayers> dec_;
    std::array<bool, kLayers> decode_{};  // layer present and wanted
    std::array<std::vector<std::uint8_t>, kLayers> out_;
    std::array<std::optional<ArithmeticEncoder>, kLayers> enc_;
    std::array<bool, kLayers> changed_{};  // encoding: the field changed somewhere in the chunk
};

}  // namespace lucent::io::laz
