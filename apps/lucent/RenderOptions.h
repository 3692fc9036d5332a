#pragma once
// The camera, light, shading, size and opacity options of `lucent render`, registered
// once so that every command that renders (render, view --headless) accepts them under
// the same names.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderOptions.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/pipelines/Scene.h"

namespace lucent::cli {

// The flags fill the text options (parsed by the library, as the Python keywords are);
// numeric options are parsed straight into `request`.
struct RenderOptionArgs : pipelines::RenderOptionText {
    CLI::App* command = nullptr;  // to ask which options the user gave
};

void AddRenderOptions(CLI::App& cmd, RenderOptionArgs& args);

// Parses the text options and validates the whole request; errors name the option.
Result<pipelines::RenderRequest> ToRenderRequest(const RenderOptionArgs& args);

// Whether the user gave the option behind a RenderRequest field name ("look_at", "bg").
bool GivenOnCommandLine(const RenderOptionArgs& args, std::string_view field);

// Reads the scene of `inputs` (warnings and progress on the terminal; only the columns
// the request uses, pipelines::FieldsToRender, `viewer` for lucent view) and applies an
// SPBR file's header settings to the request's fields the user did not give on the
// command line; fails with the CLI's one-line error.
Result<pipelines::Scene> LoadSceneFor(const std::vector<std::filesystem::path>& inputs, const RenderOptionArgs& args,
                                      pipelines::RenderRequest& request, bool quiet, bool viewer = false);

// A library error "field: message" as the CLI says it: "--flag: message".
std::string FlagError(std::string_view libraryError);

}  // namespace lucent::cli
