#pragma once
// Writing an image by its extension: .png (8-bit RGB, no gamma, with text chunks) or
// .pfm (the linear floats themselves). Both atomic (temporary file, then rename).
// Stable API: WriteImage, CheckImageOutput.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"

namespace lucent::io {

// Fails, naming the file, unless its extension is .png or .pfm.
Result<void> CheckImageOutput(const std::filesystem::path& path);

// `text` goes into the PNG's text chunks (a PFM has none).
// dpi > 0 goes into the PNG's pHYs.
Result<void> WriteImage(const ImageRGB& image, const std::filesystem::path& path,
                        const std::vector<std::pair<std::string, std::string>>& text = {}, double dpi = 0);

}  // namespace lucent::io
