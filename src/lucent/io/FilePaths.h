#pragma once
// What every command checks about the files it is given, in one place: the extension a
// format is picked by, and that an output never overwrites an input.
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Result.h"

namespace lucent::io {

// The extension in lower case with its dot (".ply"), empty if none.
std::string LowerExtension(const std::filesystem::path& path);

// Fails, naming the output, if it is the same file as one of the inputs (through any
// link or relative path).
Result<void> CheckNotAnInput(const std::filesystem::path& output, std::span<const std::filesystem::path> inputs);

}  // namespace lucent::io
