#pragma once
// What the viewer shows, as a small JSON file: camera, light and render parameters, so
// a view can be saved, loaded and turned into a `lucent render` command.
#include <filesystem>

#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::viewer {

struct ViewState {
    camera::Camera camera;            // width/height: the window's, not saved
    pipelines::RenderRequest request; // light, shading, L_R, opacity, point size, background
};

// Writes atomically; reads back every field it wrote (unknown keys are ignored, missing
// keys keep the values of `defaults`).
Result<void> SaveView(const ViewState& view, const std::filesystem::path& path);
Result<ViewState> LoadView(const std::filesystem::path& path, const ViewState& defaults);

}  // namespace lucent::viewer
