#pragma once
// BYTE14 item version 3: a record's extra bytes (formats 6-10), each byte in its own layer
// (so each extra-bytes field can be skipped), coded as its difference from the same byte
// of the channel's last point. Channel switches follow LASzip as RGB14 does (Rgb14V3.h):
// a switch back to a channel already seen codes against the last bytes of the channel it
// leaves.
#include <array>
#include <memory>
#include <optional>

#include "lucent/io/laz/LayeredItem.h"

namespace lucent::io::laz {

class Byte14V3 final : public LayeredItem {
public:
    Byte14V3(std::size_t offset, std::size_t size);

    std::size_t LayerCount() const override { return size_; }
    void StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                     std::span<const bool> skip) override;
    void DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) override;
    bool Failed() const override;
    void StartEncode(const std::uint8_t* first) override;
    void EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) override;
    void FinishEncode(std::span<std::vector<std::uint8_t>> layers) override;

private:
    struct Channel {
        std::vector<SymbolModel> models;  // one per byte
        std::vector<std::uint8_t> last;
    };
    void Start(unsigned c, const std::uint8_t* from);
    // The point's channel becomes current; returns the channel whose last bytes it is
    // coded against.
    Channel& Follow(const std::uint8_t* record);

    std::size_t offset_, size_;
    std::array<std::unique_ptr<Channel>, 4> channels_;
    std::array<bool, 4> used_{};
    unsigned current_ = 0;
    std::vector<ArithmeticDecoder> dec_;
    std::vector<char> decode_;  // per byte: layer present and wanted
    std::vector<std::vector<std::uint8_t>> out_;
    std::vector<std::optional<ArithmeticEncoder>> enc_;
    std::vector<char> changed_;
};

}  // namespace lucent::io::laz
