#pragma once
// What every subcommand shares: error printing, the progress bar, option parsing helpers.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderOptions.h"

namespace lucent::cli {

// Prints "lucent: <message>" on one line of stderr and returns the exit code 1. These
// print on rank 0 only under mpirun (Ranks.h).
int ReportError(std::string_view message);
// Prints "lucent: warning: <message>" on stderr.
void Warn(std::string_view message);
// Prints "lucent: <message>" on stderr: what a command chose (up, a named light).
void Note(std::string_view message);

// A progress bar on stderr that appears only once an operation has run for a second
// (so quick commands print nothing) and never when `quiet` or stderr is not a terminal.
ProgressFn TerminalProgress(bool quiet);

// The memory a job may use: `--memory SIZE` when given (text not empty), else the
// machine's available memory shared by `sharers` processes (MPI ranks on one node).
Result<std::uint64_t> MemoryBudget(const std::string& text, int sharers = 1);
// Where an out-of-core job puts its temporary files: `--temp DIR` when given, else the
// output's folder.
std::filesystem::path TemporaryFolder(const std::filesystem::path& temp, const std::filesystem::path& output);

// The help text of --strict, which every command that reads inputs takes.
inline constexpr const char* kStrictHelp = "Text inputs: stop at the first malformed line (default: skip and count them)";

// "x,y,z" -> vector; error names the option (the library's parser, see RenderOptions.h).
inline Result<Eigen::Vector3d> ParseVec3(std::string_view text, std::string_view option) {
    return pipelines::ParseVec3(text, option);
}

}  // namespace lucent::cli
