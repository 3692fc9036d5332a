#pragma once
// Videos of one prepared render: a light sweep (the paper's dynamic shading, Fig. 9: the
// light turned across the scan so that each family of surfaces becomes opaque in turn)
// or an orbit of the camera. The splat buffer is built once, so the cross-section s and
// the multiplicities, hence the opacity, stay those of the first frame; each frame is
// exactly the `lucent render` of its own command line (light or camera explicit, s
// given with --cross-section).
#include <functional>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

enum class AnimationKind {
    LightSweep,  // the light turned about the sweep axis (see Export.h's SweepAxis)
    Orbit,       // the eye turned about the up axis through the look-at point
};

struct AnimationPath {
    AnimationKind kind = AnimationKind::LightSweep;
    double fromDegrees = 0, toDegrees = 360;  // sweep: azimuth from the request's light; orbit: 0 to DEG
    int frames = 72;
};

// The angle of frame k: from + (to - from) * k / (frames - 1), so the last frame shows
// `to`; a whole turn (|to - from| = 360) steps by (to - from) / frames instead, so a
// looping video does not show its first frame twice.
double FrameAngleDegrees(const AnimationPath& path, int k);

// One frame as `lucent render` options would give it.
struct AnimationFrame {
    RenderRequest request;  // light (sweep) or eye and look-at (orbit) explicit, cross_section fixed
    camera::Camera camera;
    RenderReport report;    // the prepared report with this frame's request, camera and light
};

// Frame k of `path` from a render prepared by PrepareRender. Vectors are taken as the
// equivalent command writes them (9 significant digits) so the command reproduces the
// frame bit for bit.
AnimationFrame FrameOf(const PreparedRender& prepared, const AnimationPath& path, int k);

// Renders the frames in order from the prepared buffer on the CPU, handing each to
// `sink`, which may fail (e.g. a full disk) and so stop the job. Progress over all
// frames through job.progress; job.cancel stops between subsets.
using FrameSink = std::function<Result<void>(int k, const ImageRGB& image, const AnimationFrame& frame)>;
Result<void> RenderAnimation(const PreparedRender& prepared, const AnimationPath& path, const FrameSink& sink,
                             const JobControl& job = {});

// Checks frames >= 1 and finite angles, naming the field.
Result<void> Validate(const AnimationPath& path);

}  // namespace lucent::pipelines
