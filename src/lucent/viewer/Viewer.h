#pragma once
// `lucent view`: the interactive window (GLFW, OpenGL 3.3 core, Dear ImGui panel).
//
// Two back ends show the same progressive SPBR image: "gpu" draws with GlRenderer,
// "cpu" shows StochasticRenderer's image as a texture (for software-only OpenGL, remote
// desktops); "auto" picks cpu when GL_RENDERER is llvmpipe, softpipe or swrast.
//
// Mouse (CloudCompare / MeshLab conventions): left drag orbits about the look-at
// point, right or middle drag pans, the wheel zooms; Shift + left drag turns the light;
// Ctrl + click picks the surface under the cursor and lights it (again, or Ctrl + wheel:
// the next depth layer).
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::viewer {

enum class Backend { Gpu, Cpu, Auto };

Result<Backend> ParseBackend(std::string_view text);

struct ViewerOptions {
    Backend backend = Backend::Auto;
    std::vector<std::filesystem::path> inputs;  // for "copy as command"
    std::vector<std::size_t> inputEnds;         // where each input ends in the cloud (Scene::inputEnds)
    std::filesystem::path viewFile;             // JSON view to load at start; may be empty
    std::filesystem::path outputDir = ".";      // screenshots, sweeps, saved views
    // Run without a user: after `autoFrames` frames, save a screenshot of the window to
    // `autoScreenshot` and close (for tests under Xvfb). 0: interactive.
    int autoFrames = 0;
    std::filesystem::path autoScreenshot;
    // Testing: run these panel actions once the image first converges, then wait for it
    // to converge again before the screenshot: pick (the window centre), screenshot (2x),
    // sweep (4 frames), save-view, load-view (as the panel's button, rebuilding at once
    // if L_R, opacity or point size changed), copy-command, timing (orbit for 60 frames,
    // then log the median frame time while moving and the time to converge once still).
    std::vector<std::string> autoActions;
    // Progress of the preparation (at start and on rebuilds), e.g. a terminal bar: at
    // 10^8 points it takes tens of seconds.
    ProgressFn progress;
};

// Opens the window and runs until it is closed. `log` receives one-line messages the
// user should see outside the window too (commands copied, files written); `warn` the
// preparation's notes. The viewer keeps the cloud (to rebuild after a change of L_R,
// opacity or point size) besides the splat buffer. Fails with one line when no window or GL 3.3 context can be made.
Result<void> RunViewer(PointCloud cloud, const pipelines::RenderRequest& request, const ViewerOptions& options,
                       const std::function<void(std::string_view)>& log,
                       const std::function<void(std::string_view)>& warn);

}  // namespace lucent::viewer
