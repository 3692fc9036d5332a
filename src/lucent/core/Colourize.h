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
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"

namespace lucent {

enum class ColourMode { Rgb, Intensity, Height, Class, Uniform };

// "rgb", "intensity", "height", "class", "uniform"; the error lists them.
Result<ColourMode> ParseColourMode(std::string_view text);
std::string_view Name(ColourMode mode);

// What the default colour mode looks at: whether the colour and the intensity columns
// exist and vary. Min/max per channel over the points measured, so the statistics of
// parts of a cloud merge exactly (Merge) into those of the whole.
struct ColourStats {
    std::size_t points = 0;
    bool hasRgb = false, hasIntensity = false;
    std::array<std::uint8_t, 3> rgbMin{255, 255, 255}, rgbMax{0, 0, 0};
    double intensityMin = std::numeric_limits<double>::infinity();  // finite values only
    double intensityMax = -std::numeric_limits<double>::infinity();

    // A constant column shows nothing: every point would get the same colour (black for
    // the common all-zero fields, or for an intensity stretched over an empty range).
    bool RgbVaries() const { return hasRgb && rgbMin != rgbMax; }
    bool IntensityVaries() const { return hasIntensity && intensityMin < intensityMax; }
    void Merge(const ColourStats& other);
};

// Points [first, first + count) of the cloud (clamped to its size).
ColourStats MeasureColour(const PointCloud& cloud, std::size_t first = 0,
                          std::size_t count = std::numeric_limits<std::size_t>::max());

// rgb when the colour varies between points, else intensity when the "intensity" column
// varies, else uniform (grey). Greyscale colour (R = G = B, varying) is a colour.
ColourMode DefaultColourMode(const ColourStats& stats);
ColourMode DefaultColourMode(const PointCloud& cloud);

// Why the default mode set a present column aside, for a warning: "rgb is (0,0,0) at
// every point" or "intensity is 65535 at every point" (both, joined by " and "); empty
// when no present column was constant.
std::string ConstantColumnsNote(const ColourStats& stats);

// Overwrites cloud.rgba (unless mode is rgb, which only checks). Fails when the column
// the mode needs is missing: "no intensity column to colour by".
Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The same for points [first, first + count) only, their percentiles taken over those
// points (one input of a merged scene), height along `up` as above; rgba is created
// (uniformRgba) if missing.
Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::size_t first, std::size_t count,
                       std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The map height uses: t in [0, 1] (clamped) to 8-bit RGB.
std::uint32_t ViridisColour(float t);

}  // namespace lucent
