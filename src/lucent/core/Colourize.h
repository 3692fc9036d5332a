#pragma once
// Colour for scans that carry none: many laser scans have intensity only. Colourize
// fills cloud.rgba from another column:
//   rgb        keep the file's colour (fails without one)
//   intensity  grey ramp over the "intensity" column, stretched between its 1st and
//              99th percentile so that a few specular returns do not darken the rest
//   height     height along the world up (+Z unless told) through a viridis-like map,
//              stretched between its 1st and 99th percentile
//   class      ASPRS LAS classes (ground brown, vegetation greens, buildings orange-red,
//              water blue, ...) from the "classification" column; unknown classes grey
//   uniform    one colour for every point (default light grey)
// Percentiles come from a fixed sample of at most 100000 points (every k-th), so the
// result does not depend on threads or runs. Memory: the rgba column (4 bytes/point).
#include <cstdint>
#include <optional>
#include <string_view>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"

namespace lucent {

enum class ColourMode { Rgb, Intensity, Height, Class, Uniform };

// "rgb", "intensity", "height", "class", "uniform"; the error lists them.
Result<ColourMode> ParseColourMode(std::string_view text);
std::string_view Name(ColourMode mode);

// rgb when the cloud has a colour that is not black everywhere, else intensity when
// it has an "intensity" column that is not zero everywhere, else uniform (grey).
ColourMode DefaultColourMode(const PointCloud& cloud);

// Overwrites cloud.rgba (unless mode is rgb, which only checks). Fails when the column
// the mode needs is missing: "no intensity column to colour by".
Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The map height uses: t in [0, 1] (clamped) to 8-bit RGB.
std::uint32_t ViridisColour(float t);

}  // namespace lucent
