#include "lucent/io/laz/RgbCoder.h"

#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {
namespace {

inline int Low(std::uint16_t v) { return v & 0xFF; }
inline int High(std::uint16_t v) { return v >> 8; }

}  // namespace

Rgb DecodeRgb(ArithmeticDecoder& dec, RgbModels& models, const Rgb& last) {
    Rgb c{};
    const std::uint32_t used = dec.DecodeSymbol(models.byteUsed);
    auto corrected = [&](int model, int predicted) {
        return FoldByte(int(dec.DecodeSymbol(models.diff[std::size_t(model)])) + predicted);
    };
    int red = (used & 1) ? corrected(0, Low(last[0])) : Low(last[0]);
    red |= ((used & 2) ? corrected(1, High(last[0])) : High(last[0])) << 8;
    c[0] = std::uint16_t(red);
    if (used & 64) {
        // Green and blue follow red's change; blue the mean of red's and green's.
        int diff = Low(c[0]) - Low(last[0]);
        int green = (used & 4) ? corrected(2, ClampByte(diff + Low(last[1]))) : Low(last[1]);
        int blue = Low(last[2]);
        if (used & 16) {
            diff = (diff + (green - Low(last[1]))) / 2;
            blue = corrected(4, ClampByte(diff + Low(last[2])));
        }
        diff = High(c[0]) - High(last[0]);
        int greenHigh = (used & 8) ? corrected(3, ClampByte(diff + High(last[1]))) : High(last[1]);
        int blueHigh = High(last[2]);
        if (used & 32) {
            diff = (diff + (greenHigh - High(last[1]))) / 2;
            blueHigh = corrected(5, ClampByte(diff + High(last[2])));
        }
        c[1] = std::uint16_t(green | (greenHigh << 8));
        c[2] = std::uint16_t(blue | (blueHigh << 8));
    } else {
        c[1] = c[2] = c[0];
    }
    return c;
}

std::uint32_t EncodeRgb(ArithmeticEncoder& enc, RgbModels& models, const Rgb& last, const Rgb& c) {
    std::uint32_t used = 0;
    for (int k = 0; k < 3; ++k) {
        used |= std::uint32_t(Low(last[std::size_t(k)]) != Low(c[std::size_t(k)])) << (2 * k);
        used |= std::uint32_t(High(last[std::size_t(k)]) != High(c[std::size_t(k)])) << (2 * k + 1);
    }
    used |= std::uint32_t(c[0] != c[1] || c[0] != c[2]) << 6;  // not grey
    enc.EncodeSymbol(models.byteUsed, used);
    auto put = [&](int model, int value) { enc.EncodeSymbol(models.diff[std::size_t(model)], FoldByte(value)); };
    int diffLow = 0, diffHigh = 0;
    if (used & 1) {
        diffLow = Low(c[0]) - Low(last[0]);
        put(0, diffLow);
    }
    if (used & 2) {
        diffHigh = High(c[0]) - High(last[0]);
        put(1, diffHigh);
    }
    if (used & 64) {
        if (used & 4) put(2, Low(c[1]) - ClampByte(diffLow + Low(last[1])));
        if (used & 16) {
            diffLow = (diffLow + Low(c[1]) - Low(last[1])) / 2;
            put(4, Low(c[2]) - ClampByte(diffLow + Low(last[2])));
        }
        if (used & 8) put(3, High(c[1]) - ClampByte(diffHigh + High(last[1])));
        if (used & 32) {
            diffHigh = (diffHigh + High(c[1]) - High(last[1])) / 2;
            put(5, High(c[2]) - ClampByte(diffHigh + High(last[2])));
        }
    }
    return used;
}

}  // namespace lucent::io::laz
