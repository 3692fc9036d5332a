#include "lucent/io/FilePaths.h"

#include <algorithm>
#include <cctype>
#include <optional>

#include <fmt/core.h>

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

namespace {

// The one integer field of a frame pattern: where it starts, its length, its width.
struct FrameField {
    std::size_t begin = 0, length = 0;
    int width = 0;
};

Result<FrameField> FindFrameField(const std::string& text) {
    std::optional<FrameField> found;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') continue;
        if (i + 1 < text.size() && text[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        int width = 0;
        while (j < text.size() && std::isdigit((unsigned char)text[j]) && width < 100) width = width * 10 + (text[j++] - '0');
        if (j >= text.size() || text[j] != 'd' || width > 12)
            return Fail(fmt::format("{}: a frame pattern takes one %d or %0Nd (N <= 12) and no other % field", text));
        if (found) return Fail(fmt::format("{}: a frame pattern takes only one %d field", text));
        found = FrameField{i, j + 1 - i, width};
        i = j;
    }
    if (!found) return Fail(fmt::format("{}: numbered frames need a %d or %0Nd field, e.g. frame_%04d.png", text));
    return *found;
}

}  // namespace

Result<void> CheckFramePattern(const std::filesystem::path& pattern) {
    auto field = FindFrameField(pattern.string());
    if (!field) return Fail(field.error());
    return {};
}

std::filesystem::path FramePath(const std::filesystem::path& pattern, int k) {
    const std::string text = pattern.string();
    const FrameField f = *FindFrameField(text);
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (i == f.begin) {
            out += fmt::format("{:0{}d}", k, f.width);
            i += f.length - 1;
        } else if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') {
            out += '%';
            ++i;
        } else {
            out += text[i];
        }
    }
    return out;
}

Result<void> CheckFreeSpace(const std::filesystem::path& output, std::uint64_t bytes) {
    std::filesystem::path folder = output.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code error;
    const std::filesystem::space_info space = std::filesystem::space(folder, error);
    if (error) return {};  // unknown: the write itself will say
    if (space.available >= bytes) return {};
    return Fail(fmt::format("{}: needs about {:.1f} GB on {}, which has {:.1f} GB free", output.string(), double(bytes) / 1e9,
                            folder.string(), double(space.available) / 1e9));
}

}  // namespace lucent::io
