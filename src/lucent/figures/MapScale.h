#pragma once
// Orthographic views at a known scale: a print at 1:N and D dots per inch, or so many
// metres per pixel, turned into the view's height in the cloud's own units; and the
// files a GIS reads such a plan with (the PNG's pHYs resolution, an ESRI world file).
#include <optional>
#include <string>

#include "lucent/camera/Camera.h"
#include "lucent/core/Result.h"
#include "lucent/figures/LinearUnit.h"

namespace lucent::figures {

constexpr double kMetresPerInch = 0.0254;

// World units per pixel of a print at 1:N and `dpi`: a pixel is 0.0254 / dpi m on
// paper and N times that in the world.
double WorldPerPixelAtScale(double denominator, double dpi, const LinearUnit& unit);

struct MapScale {
    double worldPerPixel = 0;           // cloud units per pixel
    std::optional<double> dpi;          // when a print resolution was given
    std::optional<double> denominator;  // N of 1:N, when dpi is known
    LinearUnit unit;
};

// The scale of an orthographic camera: orthoHeight / height units per pixel, and 1:N at
// `dpi` when given.
MapScale ScaleOf(const camera::Camera& camera, std::optional<double> dpi, const LinearUnit& unit);

// "1:100 at 300 dpi; 0.00846667 m per pixel" (the PNG's lucent:scale text).
std::string Describe(const MapScale& scale);

// Whether the camera looks straight down world -Z (within 1e-9): a plan a world file
// can describe.
bool LooksStraightDown(const camera::Camera& camera);

// The six lines of an ESRI world file for the image of an orthographic camera looking
// straight down -Z: x and y pixel sizes with the rotation terms of the screen axes, and
// the world x, y of the centre of the top-left pixel. Fails, saying why, otherwise.
Result<std::string> WorldFileText(const camera::Camera& camera);

}  // namespace lucent::figures
