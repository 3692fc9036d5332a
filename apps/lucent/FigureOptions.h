#pragma once
// The clip, edge, photo background and print tile flags of `lucent render` and `lucent
// view` (pipelines/Clipping.h, spbr/EdgeHighlight.h, pipelines/PhotoBackground.h,
// pipelines/TiledPrint.h), registered with the other render options; the library's
// ParseRenderOptions reads what they fill.
#include <CLI/CLI.hpp>

#include "lucent/pipelines/RenderOptions.h"

namespace lucent::cli {

void AddClipAndEdgeOptions(CLI::App& cmd, pipelines::RenderOptionText& text);

}  // namespace lucent::cli
