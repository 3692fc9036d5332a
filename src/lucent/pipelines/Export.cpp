#include "lucent/pipelines/Export.h"

#include <numbers>
#include <optional>
#include <system_error>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "lucent/io/PngFile.h"
#include "lucent/io/VideoFile.h"

namespace lucent::pipelines {

std::filesystem::path FreshName(const std::filesystem::path& dir, std::string_view stem, std::string_view ext) {
    for (int i = 0;; ++i) {
        auto p = dir / fmt::format("{}-{:04d}{}", stem, i, ext);
        if (!std::filesystem::exists(p)) return p;
    }
}

Result<std::filesystem::path> WriteScreenshot(const ImageRGB& image, const std::filesystem::path& dir,
                                              const std::string& command) {
    const auto path = FreshName(dir, "lucent-shot", ".png");
    LUCENT_TRY(io::WritePng(image, path, {{"lucent:command", command}}));
    return path;
}

Eigen::Vector3d SweepAxis(shading::LightSpace space, const Eigen::Vector3d& worldUp) {
    return space == shading::LightSpace::World ? Eigen::Vector3d(worldUp.normalized()) : Eigen::Vector3d::UnitY();
}

std::vector<Eigen::Vector3d> SweepDirections(const Eigen::Vector3d& start, const Eigen::Vector3d& axis, int frames) {
    std::vector<Eigen::Vector3d> lights;
    for (int f = 0; f < frames; ++f) lights.push_back(Eigen::AngleAxisd(2 * std::numbers::pi * f / frames, axis) * start);
    return lights;
}

Result<SweepFiles> WriteLightSweep(const std::filesystem::path& dir, const std::vector<Eigen::Vector3d>& lights,
                                   const std::function<ImageRGB(const Eigen::Vector3d& light)>& render) {
    SweepFiles out;
    out.folder = FreshName(dir, "lucent-sweep", "");
    std::error_code ec;
    std::filesystem::create_directories(out.folder, ec);
    if (ec) return Fail(fmt::format("{}: cannot create the folder: {}", out.folder.string(), ec.message()));
    const std::string folder = out.folder.string();
    std::optional<io::VideoWriter> video;
    for (std::size_t f = 0; f < lights.size(); ++f) {
        const ImageRGB frame = render(lights[f]);
        LUCENT_TRY(io::WritePng(frame, out.folder / fmt::format("frame-{:04d}.png", f)));
        if (f == 0)
            if (auto opened = io::VideoWriter::Open(folder + ".mp4", frame.width, frame.height, 24)) video = std::move(*opened);
        // The video is a convenience beside the frames: if ffmpeg fails, the frames and
        // the command line printed for them remain.
        if (video && !video->Write(frame)) video.reset();
    }
    if (video && video->Finish()) out.video = folder + ".mp4";
    out.ffmpeg = fmt::format("ffmpeg -framerate 24 -i {}/frame-%04d.png -pix_fmt yuv420p -c:v libx264 {}.mp4", folder, folder);
    return out;
}

}  // namespace lucent::pipelines
