#pragma once
// The camera, light, shading, size and opacity options of `lucent render`, registered
// once so that every command that renders (render, view --headless) accepts them under
// the same names.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lucent/core/Result.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::cli {

struct RenderOptionArgs {
    std::string size = "1024x1024", bg = "black", lightSpace = "view", light;
    std::string eye, lookAt, up = "0,0,1", colour;
    double opacity = 0.25;
    bool naturalDensity = false;
    pipelines::RenderRequest request;  // numeric options are parsed straight into it
    CLI::App* command = nullptr;       // to ask which options the user gave
};

void AddRenderOptions(CLI::App& cmd, RenderOptionArgs& args);

// Settings read from an SPBR file's header (#/RepeatLevel, #/CameraPosition, ...) become
// the defaults of the options the user did not give: command-line options override
// the file. Returns notes on directives Lucent does not use.
std::vector<std::string> ApplySpbrSettings(const io::SpbrSettings& settings, RenderOptionArgs& args);

// Parses the text options and validates the whole request; errors name the option.
Result<pipelines::RenderRequest> ToRenderRequest(const RenderOptionArgs& args);

}  // namespace lucent::cli
