#include "lucent/figures/MapScale.h"

#include <cmath>

#include <fmt/core.h>

namespace lucent::figures {

double WorldPerPixelAtScale(double denominator, double dpi, const LinearUnit& unit) {
    return denominator * kMetresPerInch / dpi / unit.metres;
}

MapScale ScaleOf(const camera::Camera& camera, std::optional<double> dpi, const LinearUnit& unit) {
    MapScale s;
    s.worldPerPixel = camera.orthoHeight / camera.height;
    s.dpi = dpi;
    s.unit = unit;
    if (dpi) s.denominator = s.worldPerPixel * unit.metres / (kMetresPerInch / *dpi);
    return s;
}

std::string Describe(const MapScale& s) {
    std::string text;
    if (s.denominator && s.dpi) text = fmt::format("1:{:.6g} at {:.6g} dpi; ", *s.denominator, *s.dpi);
    return text + fmt::format("{:.6g} {} per pixel{}", s.worldPerPixel, s.unit.symbol,
                              s.unit.fromCrs ? "" : " (unit not in the CRS: metres assumed)");
}

bool LooksStraightDown(const camera::Camera& camera) {
    return camera.Forward().dot(Eigen::Vector3d(0, 0, -1)) > 1 - 1e-9;
}

Result<std::string> WorldFileText(const camera::Camera& c) {
    if (!c.orthographic) return Fail("world_file: needs an orthographic view (--ortho)");
    if (!LooksStraightDown(c))
        return Fail("world_file: needs a plan, looking straight down the world's -Z (e.g. --view-from top with a "
                    "Z-up cloud)");
    const double px = c.orthoHeight / c.height;
    const Eigen::Vector3d right = c.Right(), up = c.TrueUp();
    // The centre of the top-left pixel: from the look-at, half the image less half a pixel.
    const Eigen::Vector3d topLeft =
        c.lookAt - right * (0.5 * c.width - 0.5) * px + up * (0.5 * c.height - 0.5) * px;
    // Lines: A (x per column), D (y per column), B (x per row), E (y per row), C, F.
    // + 0.0 writes -0 as 0.
    return fmt::format("{:.12g}\n{:.12g}\n{:.12g}\n{:.12g}\n{:.12f}\n{:.12f}\n", right.x() * px + 0.0,
                       right.y() * px + 0.0, -up.x() * px + 0.0, -up.y() * px + 0.0, topLeft.x(), topLeft.y());
}

}  // namespace lucent::figures
