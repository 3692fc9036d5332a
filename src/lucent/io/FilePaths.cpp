#include "lucent/io/FilePaths.h"

#include <algorithm>
#include <cctype>

namespace lucent::io {

std::string LowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

Result<void> CheckNotAnInput(const std::filesystem::path& output, std::span<const std::filesystem::path> inputs) {
    std::error_code ec;
    if (!std::filesystem::exists(output, ec)) return {};
    for (const auto& in : inputs)
        if (std::filesystem::equivalent(in, output, ec))
            return Fail(output.string() + ": output would overwrite the input " + in.string());
    return {};
}

}  // namespace lucent::io
