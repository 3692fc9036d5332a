#pragma once
// Portable Float Map: "PF\n<width> <height>\n-1.0\n", then float32 RGB little endian,
// rows from the bottom of the image to the top. Values are stored as they are
// (linear, unclamped), so a PFM keeps exactly what the renderer averaged.
#include <filesystem>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"

namespace lucent::io {

// Written atomically (temporary file + rename).
Result<void> WritePfm(const ImageRGB& image, const std::filesystem::path& path);

// Reads colour ("PF") and greyscale ("Pf", replicated to RGB) maps of either byte order
// (the sign of the scale). Errors name the file.
Result<ImageRGB> ReadPfm(const std::filesystem::path& path);

}  // namespace lucent::io
