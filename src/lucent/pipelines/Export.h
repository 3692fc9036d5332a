#pragma once
// The files a view is exported as, with no window needed: screenshots and light sweeps (PNG
// frames plus the ffmpeg line that makes a video of them), under names never taken yet.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/shading/Light.h"

namespace lucent::pipelines {

// The first name `stem-NNNN<ext>` in `dir` not taken yet (ext may be empty: a folder).
std::filesystem::path FreshName(const std::filesystem::path& dir, std::string_view stem, std::string_view ext);

// Writes `image` as the next `lucent-shot-NNNN.png` in `dir`, with `command` (the
// equivalent `lucent render` line) as its lucent:command text. Returns the path.
Result<std::filesystem::path> WriteScreenshot(const ImageRGB& image, const std::filesystem::path& dir,
                                              const std::string& command);

// The axis a light sweep turns about: the world up for a world-space light, the view's
// y (up on screen) for a view-space one. Unit.
Eigen::Vector3d SweepAxis(shading::LightSpace space, const Eigen::Vector3d& worldUp);

// `frames` light directions a full turn about the unit `axis`, equal steps, the first
// `start`.
std::vector<Eigen::Vector3d> SweepDirections(const Eigen::Vector3d& start, const Eigen::Vector3d& axis, int frames);

struct SweepFiles {
    std::filesystem::path folder;  // holds frame-0000.png, frame-0001.png, ...
    std::filesystem::path video;   // folder.mp4 (H.264, 24 frames/s); empty when ffmpeg could not start
    std::string ffmpeg;            // the command line that turns the frames into folder.mp4
};

// Renders one frame per light with `render` into a new `lucent-sweep-NNNN` folder of `dir`,
// and the same frames into the video beside it when Debian's ffmpeg is installed.
Result<SweepFiles> WriteLightSweep(const std::filesystem::path& dir, const std::vector<Eigen::Vector3d>& lights,
                                   const std::function<ImageRGB(const Eigen::Vector3d& light)>& render);

}  // namespace lucent::pipelines
