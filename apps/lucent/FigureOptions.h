#pragma once
// The figure options of `lucent render` and `lucent view`: clip boxes, slabs and section
// planes (pipelines/Clipping.h) and edge highlighting (spbr/EdgeHighlight.h), registered
// with the other render options.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::cli {

struct FigureOptionArgs {
    std::vector<std::string> clipBoxes, clipSlabs, sections;
    bool clipInvert = false;
    bool edges = false;
    double edgeStrength = spbr::EdgeHighlight{}.strength, edgeThreshold = spbr::EdgeHighlight{}.threshold;
    std::string edgeColour;
};

void AddFigureOptions(CLI::App& cmd, FigureOptionArgs& args);

// Parses the tokens into request.clip and request.edges; errors name the option.
Result<void> ApplyFigureOptions(const FigureOptionArgs& args, pipelines::RenderRequest& request);

}  // namespace lucent::cli
