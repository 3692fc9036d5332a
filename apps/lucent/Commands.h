#pragma once
// Each subcommand lives in its own file and registers itself here. `run` is set to the
// subcommand's action when CLI11 selects it; it returns the process exit code.
#include <functional>

#include <CLI/CLI.hpp>

namespace lucent::cli {

using Action = std::function<int()>;

void AddRenderCommand(CLI::App& app, Action& action);
void AddGenerateCommand(CLI::App& app, Action& action);
void AddNormalsCommand(CLI::App& app, Action& action);
void AddInfoCommand(CLI::App& app, Action& action);
void AddConvertCommand(CLI::App& app, Action& action);
void AddViewCommand(CLI::App& app, Action& action);
void AddPlanesCommand(CLI::App& app, Action& action);
void AddAnimateCommand(CLI::App& app, Action& action);

}  // namespace lucent::cli
