#pragma once
// The scale bar of an orthographic figure (bottom left: alternating segments, 1-2-5
// lengths, labelled in the cloud's unit, with the 1:N scale when known) and a north
// arrow (top right) when the CRS says where north is. Drawn with Cairo over the linear
// image, so PNG and PFM outputs both carry it.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "lucent/core/Image.h"
#include "lucent/figures/MapScale.h"

namespace lucent::figures {

struct ScaleBarLength {
    double units = 1;    // the length shown, in the cloud's unit: 1, 2 or 5 x 10^k
    double pixels = 0;   // its length on the image
    int segments = 5;    // alternating black and white parts: 5 of 1, 4 of 0.5, 5 of 0.2 x 10^k
    std::string label;   // "20 m", "0.5 ft (US)"
};

// The longest 1-2-5 length whose bar is at most `maxPixels` long.
ScaleBarLength ChooseScaleBar(double worldPerPixel, double maxPixels, const LinearUnit& unit);

// `north`: the on-screen direction of grid north (x right, y down, unit), when known.
// Ink is white on dark backgrounds, black on light ones, with a halo of the other.
void DrawScaleBar(ImageRGB& image, const MapScale& scale, const std::optional<Eigen::Vector2d>& north,
                  const Eigen::Vector3f& background);
// The same over `window`, the pixels from (x0, y0) of a width x height image (a tile of a
// print): laid out for the whole image and shifted by whole pixels, so each pixel gets
// what the whole image's would.
void DrawScaleBar(ImageRGB& window, int x0, int y0, int width, int height, const MapScale& scale,
                  const std::optional<Eigen::Vector2d>& north, const Eigen::Vector3f& background);

}  // namespace lucent::figures
