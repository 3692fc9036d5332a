#include "lucent/io/ImageFile.h"

#include "lucent/io/FilePaths.h"
#include "lucent/io/PfmFile.h"
#include "lucent/io/PngFile.h"

namespace lucent::io {

Result<void> CheckImageOutput(const std::filesystem::path& path) {
    const std::string ext = LowerExtension(path);
    if (ext != ".png" && ext != ".pfm") return Fail(path.string() + ": output must end in .png or .pfm");
    return {};
}

Result<void> WriteImage(const ImageRGB& image, const std::filesystem::path& path,
                        const std::vector<std::pair<std::string, std::string>>& text, double dpi) {
    LUCENT_TRY(CheckImageOutput(path));
    if (LowerExtension(path) == ".png") return WritePng(image, path, text, dpi);
    return WritePfm(image, path);
}

}  // namespace lucent::io
