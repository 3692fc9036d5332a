#include "lucent/io/laz/PointwiseChunkCodec.h"

#include <algorithm>
#include <string>

#include "lucent/io/laz/ArithmeticEncoder.h"

namespace lucent::io::laz {

Result<std::size_t> PointwiseChunkDecoder::Decode(std::span<const std::uint8_t> bytes, std::size_t count,
                                                  std::vector<std::uint8_t>& out) {
    const std::size_t stride = items_.recordLength;
    if (count == 0) {
        out.clear();
        return std::size_t(0);
    }
    if (bytes.size() < stride)
        return Fail("chunk is " + std::to_string(bytes.size()) + " bytes, shorter than its first " + std::to_string(stride) + "-byte record");
    // Room for a first stretch of points; doubled as they decode. A cut-off stream reads
    // as zeros, which may decode for ever as valid symbols, so every doubling first
    // checks that the decoder is still inside its bytes: work and memory stay bounded by
    // what the bytes hold, whatever the count claims.
    // The buffer is reused from chunk to chunk: it is only grown (zero-filling costs
    // 5% of decoding), and what an earlier chunk left in it is overwritten.
    constexpr std::size_t kFirstStretch = 4096;
    std::size_t room = std::min(count, std::max(kFirstStretch, out.size() / stride));
    if (out.size() < room * stride) out.resize(room * stride);
    std::copy(bytes.begin(), bytes.begin() + std::ptrdiff_t(stride), out.begin());
    const std::size_t n = items_.codecs.size();
    for (std::size_t k = 0; k < n; ++k) items_.codecs[k]->Init(out.data() + items_.offsets[k]);
    dec_.Start(bytes.subspan(stride));
    for (std::size_t i = 1; i < count; ++i) {
        if (i == room) {
            if (dec_.Overrun() || dec_.Failed())
                return Fail(std::string(dec_.Failed() ? "corrupt" : "truncated") + " after " + std::to_string(i) + " of " +
                            std::to_string(count) + " points");
            room = std::min(count, 2 * room);
            if (out.size() < room * stride) out.resize(room * stride);
        }
        std::uint8_t* record = out.data() + i * stride;
        for (std::size_t k = 0; k < n; ++k) items_.codecs[k]->Decode(dec_, record + items_.offsets[k]);
    }
    if (dec_.Failed()) return Fail("corrupt (a symbol outside its model) in " + std::to_string(count) + " points");
    if (dec_.Overrun())
        return Fail("truncated: its " + std::to_string(count) + " points need more than its " + std::to_string(bytes.size()) + " bytes");
    out.resize(count * stride);  // shrinks at most: no allocation, no fill
    return stride + dec_.BytesConsumed();
}

void PointwiseChunkEncoder::Encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) {
    if (count == 0) return;
    const std::size_t stride = items_.recordLength;
    out.insert(out.end(), records, records + stride);
    const std::size_t n = items_.codecs.size();
    for (std::size_t k = 0; k < n; ++k) items_.codecs[k]->Init(records + items_.offsets[k]);
    ArithmeticEncoder enc(out);
    for (std::size_t i = 1; i < count; ++i) {
        const std::uint8_t* record = records + i * stride;
        for (std::size_t k = 0; k < n; ++k) items_.codecs[k]->Encode(enc, record + items_.offsets[k]);
    }
    enc.Done();
}

}  // namespace lucent::io::laz
