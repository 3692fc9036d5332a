#pragma once
// The clip and edge flags of `lucent render` and `lucent view` (pipelines/Clipping.h,
// spbr/EdgeHighlight.h), registered with the other render options; the library's
// ParseRenderOptions reads what they fill.
#include <CLI/CLI.hpp>

#include "lucent/pipelines/RenderOptions.h"

namespace lucent::cli {

void AddClipAndEdgeOptions(CLI::App& cmd, pipelines::RenderOptionText& text);

}  // namespace lucent::cli
