#pragma once
// Photographs read as 8-bit RGB, for a figure's background (--bg-image): PNG through
// libpng (io/PngFile.h) and JPEG through Debian's libjpeg-turbo, told apart by their
// first bytes rather than the extension. 3 bytes per pixel, the smallest form that loses
// nothing of either format's usual 8-bit files.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lucent/core/Result.h"

namespace lucent::io {

struct PhotoRGB8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3, row-major from the top row
};

// The largest photo accepted, in pixels (a 16k x 16k panorama): a header claiming more
// is refused before anything is allocated.
inline constexpr std::int64_t kMaxPhotoPixels = std::int64_t(1) << 28;

// Reads a PNG or JPEG (greyscale and CMYK JPEGs converted to RGB, PNG alpha dropped).
// Errors are one line naming the file: not a photo, a damaged or truncated file, a
// header claiming more pixels than kMaxPhotoPixels.
Result<PhotoRGB8> ReadPhoto(const std::filesystem::path& path);
// The same from bytes in memory (the fuzzer's way in); errors name `file`.
Result<PhotoRGB8> DecodePhoto(std::span<const std::byte> bytes, const std::string& file);

}  // namespace lucent::io
