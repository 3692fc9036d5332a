#pragma once
// A linear RGB float image, row 0 at the top. Values are what the renderer averaged,
// normally in [0, 1]; no gamma is applied anywhere in Lucent.
// Stable API: ImageRGB.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Result.h"

namespace lucent {

struct ImageRGB {
    int width = 0, height = 0;
    std::vector<float> rgb;  // width * height * 3, row-major from the top row

    ImageRGB() = default;
    ImageRGB(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0.f) {}

    Eigen::Vector3f At(int px, int py) const {
        const std::size_t i = (std::size_t(py) * std::size_t(width) + std::size_t(px)) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

// A linear value as an 8-bit display byte: round(clamp(v, 0, 1) * 255), NaN as 0, no
// gamma (PNG files and video frames alike).
inline std::uint8_t DisplayByte(float v) {
    if (!(v > 0.f)) return 0;
    if (v >= 1.f) return 255;
    return std::uint8_t(std::lround(v * 255.f));
}

// Checks that the image is non-empty and its buffer matches its size, before a writer
// turns it into `file`; the error names the file.
inline Result<void> CheckImageShape(const ImageRGB& image, const std::string& file) {
    if (image.width <= 0 || image.height <= 0)
        return Fail(file + ": cannot write an empty image (" + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + ")");
    if (image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
        return Fail(file + ": image has " + std::to_string(image.rgb.size()) + " values for " +
                    std::to_string(image.width) + "x" + std::to_string(image.height) + " pixels");
    return {};
}

}  // namespace lucent
