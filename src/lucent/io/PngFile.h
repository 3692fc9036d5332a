#pragma once
// 8-bit RGB PNG files via libpng. Writing maps each linear value to round(clamp(v, 0, 1)
// * 255), with no gamma curve (Lucent applies none anywhere), and stores key/value
// text (the render parameters) as tEXt chunks. Written atomically.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"

namespace lucent::io {

// tEXt key/value pairs in file order. Keys: 1-79 printable Latin-1 characters.
using PngText = std::vector<std::pair<std::string, std::string>>;

// dpi > 0: the print resolution, stored as pHYs in pixels per metre.
Result<void> WritePng(const ImageRGB& image, const std::filesystem::path& path, const PngText& text = {},
                      double dpi = 0);

struct PngImage {
    ImageRGB image;  // value = byte / 255
    PngText text;    // tEXt, zTXt and iTXt chunks
    double dpi = 0;  // from pHYs in pixels per metre; 0 when absent
};

// Reads any PNG libpng reads (palette, grey, 16-bit, alpha) as 8-bit RGB; alpha is
// dropped. Errors name the file.
Result<PngImage> ReadPng(const std::filesystem::path& path);

}  // namespace lucent::io
