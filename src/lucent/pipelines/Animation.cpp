#include "lucent/pipelines/Animation.h"

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "lucent/pipelines/Export.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::pipelines {
namespace {

// A number or vector as the equivalent command writes it (9 significant digits) and the
// CLI reads it back.
double AsWritten(double v) { return std::stod(fmt::format("{:.9g}", v)); }
Eigen::Vector3d AsWritten(const Eigen::Vector3d& v) { return {AsWritten(v.x()), AsWritten(v.y()), AsWritten(v.z())}; }

// The light `--light <its text>` parses to: its written text read back until the text no
// longer changes (reading normalises, and a normalised vector may print differently).
shading::Light AsWritten(shading::Light light, const Eigen::Vector3d& up) {
    for (int round = 0; round < 8; ++round) {
        const std::string text = shading::FormatLight(light, up);
        auto parsed = shading::ParseLight(text, light.space, up);
        if (!parsed) break;  // cannot happen for a light FormatLight wrote
        const bool stable = shading::FormatLight(*parsed, up) == text;
        light = *parsed;
        if (stable) break;
    }
    return light;
}

double Radians(double degrees) { return degrees * std::numbers::pi / 180; }

}  // namespace

Result<void> Validate(const AnimationPath& path) {
    if (path.frames < 1 || path.frames > 100000)
        return Fail(fmt::format("frames: must lie in [1, 100000], got {}", path.frames));
    if (!std::isfinite(path.fromDegrees) || !std::isfinite(path.toDegrees))
        return Fail(path.kind == AnimationKind::Orbit ? "orbit: the angle must be a finite number of degrees"
                                                      : "light_sweep: the angles must be finite numbers of degrees");
    return {};
}

double FrameAngleDegrees(const AnimationPath& path, int k) {
    const double span = path.toDegrees - path.fromDegrees;
    const bool wholeTurn = std::abs(std::abs(span) - 360) < 1e-9;
    const int steps = wholeTurn ? path.frames : std::max(path.frames - 1, 1);
    return path.fromDegrees + span * double(k) / double(steps);
}

AnimationFrame FrameOf(const PreparedRender& prepared, const AnimationPath& path, int k) {
    AnimationFrame f;
    f.request = prepared.report.resolved;
    f.request.crossSection = prepared.frame.crossSection;
    f.request.pointSizePx.reset();
    f.camera = prepared.report.camera;
    const Eigen::Vector3d up = prepared.report.up;
    const Eigen::AngleAxisd turn(Radians(FrameAngleDegrees(path, k)),
                                 path.kind == AnimationKind::Orbit ? up.normalized()
                                                                   : SweepAxis(f.request.light.space, up));
    if (path.kind == AnimationKind::LightSweep) {
        f.request.light.direction = turn * f.request.light.direction;
        f.request.light.sceneName.clear();  // top and bottom no longer name it once turned
        f.request.light = AsWritten(f.request.light, up);
    } else {
        f.camera.eye = f.camera.lookAt + turn * (f.camera.eye - f.camera.lookAt);
    }
    f.camera.lookAt = AsWritten(f.camera.lookAt);
    f.camera.eye = AsWritten(f.camera.eye);
    f.request.eye = f.camera.eye, f.request.lookAt = f.camera.lookAt;
    if (f.camera.orthographic) {
        f.camera.orthoHeight = AsWritten(f.camera.orthoHeight);
        f.request.orthoHeight = f.camera.orthoHeight;
    }
    f.report = prepared.report;
    f.report.resolved = f.request;
    f.report.camera = f.camera;
    f.report.lightWorld = shading::WorldLightDirection(f.request.light, f.camera);
    f.report.pointSizePx = spbr::PointSizeOfCrossSection(f.camera, f.request.crossSection.value());
    f.report.renderer = "cpu";  // RenderAnimation draws on the CPU, as `lucent render` does by default
    return f;
}

Result<void> RenderAnimation(const PreparedRender& prepared, const AnimationPath& path, const FrameSink& sink,
                             const JobControl& job) {
    LUCENT_TRY(Validate(path));
    render_cpu::StochasticRenderer renderer(prepared.buffer);
    for (int k = 0; k < path.frames; ++k) {
        const AnimationFrame frame = FrameOf(prepared, path, k);
        const spbr::FrameSettings settings = MakeFrameSettings(frame.request, frame.camera, prepared.frame.crossSection);
        const ProgressFn perFrame = [&](std::string_view, double fraction) {
            ReportProgress(job.progress, "rendering frames", (k + fraction) / path.frames);
        };
        ImageRGB image = renderer.Render(settings, job.progress ? perFrame : ProgressFn{}, job.cancel);
        if (IsCancelled(job.cancel)) return Fail("cancelled");
        DrawOverlays(image, frame.request, frame.report);
        LUCENT_TRY(sink(k, image, frame));
    }
    ReportProgress(job.progress, "rendering frames", 1.0);
    return {};
}

}  // namespace lucent::pipelines
