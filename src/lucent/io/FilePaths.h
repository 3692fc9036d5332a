#pragma once
// What every command checks about the files it is given, in one place: the extension a
// format is picked by, and that an output never overwrites an input.
#include <cstdint>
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

// Numbered frames: a pattern holding one printf-style integer field, %d or %0Nd
// (frame_%04d.png; %% is a literal %). Fails, naming the pattern, for none, two, or
// another conversion.
// Fails, naming the folder, when the file system holding `output` has less than `bytes`
// free for it (checked before a long job writes a large file, not after).
Result<void> CheckFreeSpace(const std::filesystem::path& output, std::uint64_t bytes);

Result<void> CheckFramePattern(const std::filesystem::path& pattern);
// The pattern with its field replaced by k (the pattern must have passed the check).
std::filesystem::path FramePath(const std::filesystem::path& pattern, int k);

}  // namespace lucent::io
