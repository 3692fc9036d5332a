#pragma once
// Where each field sits in a LAS point record, per point format (LAS 1.4 R15, table 7ff.).
// Shared by the reader and the writer.
#include <cstddef>

namespace lucent::io {

struct LasLayout {
    std::size_t size = 20;  // bytes of the standard fields
    bool extended = false;  // formats 6-10: 4-bit returns, 8-bit class, 16-bit scan angle
    int gpsTime = -1;       // byte offsets; -1 when the format lacks the field
    int rgb = -1;
    int nir = -1;

    static constexpr LasLayout For(int format) {
        switch (format) {
            case 0: return {20, false, -1, -1, -1};
            case 1: return {28, false, 20, -1, -1};
            case 2: return {26, false, -1, 20, -1};
            case 3: return {34, false, 20, 28, -1};
            case 4: return {57, false, 20, -1, -1};  // + wave packet (29 bytes, skipped)
            case 5: return {63, false, 20, 28, -1};
            case 6: return {30, true, 22, -1, -1};
            case 7: return {36, true, 22, 30, -1};
            case 8: return {38, true, 22, 30, 36};
            case 9: return {59, true, 22, -1, -1};
            case 10: return {67, true, 22, 30, 36};
            default: return {};
        }
    }
};

}  // namespace lucent::io
