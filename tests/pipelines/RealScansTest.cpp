// Every real scan of at least 1,000 points in ../shared/data, rendered as `lucent render
// SCAN -o out.png` renders it (LoadScene and the request's defaults, nothing given): the
// object is not black. Skipped where the folder is absent.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "lucent/io/FilePaths.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::pipelines {
namespace {

const std::filesystem::path kData = LUCENT_SHARED_DATA_DIR;

std::vector<std::filesystem::path> RealScans() {
    std::vector<std::filesystem::path> scans;
    if (!std::filesystem::is_directory(kData)) return scans;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(kData)) {
        const auto readable = io::ReadableExtensions();
        if (!entry.is_regular_file() ||
            std::find(readable.begin(), readable.end(), io::LowerExtension(entry.path())) == readable.end())
            continue;
        // SOURCE.txt and README.txt describe the scans (.txt also names XYZ text). The
        // .laz samples are read through their .decoded.las references.
        const std::string name = entry.path().filename().string();
        if (name == "SOURCE.txt" || name == "README.txt") continue;
        scans.push_back(entry.path());
    }
    std::sort(scans.begin(), scans.end());
    return scans;
}

// Rec. 709 luminance of a pixel in [0, 1].
double Luminance(const ImageRGB& image, int x, int y) {
    const Eigen::Vector3f p = image.At(x, y);
    return 0.2126 * p.x() + 0.7152 * p.y() + 0.0722 * p.z();
}

// Mean luminance over the object's pixels: those some subset covered.
TEST(RealScans, EveryScanRendersVisiblyWithNoOption) {
    const auto scans = RealScans();
    if (scans.empty()) GTEST_SKIP() << kData << " is absent (real scans live outside the repo)";
    int rendered = 0;
    for (const auto& path : scans) {
        const std::vector<std::filesystem::path> inputs{path};
        auto scene = LoadScene(inputs);
        if (!scene) {  // LAZ, which Lucent does not read: its .decoded.las twin stands in
            std::printf("%s: skipped: %s\n", path.filename().string().c_str(), scene.error().c_str());
            continue;
        }
        if (scene->cloud.Size() < 1000) continue;
        const RenderRequest request;  // lucent render's defaults
        auto cloud = PrepareCloud(std::move(scene->cloud), request);
        ASSERT_TRUE(cloud) << path << ": " << cloud.error();
        auto prepared = PrepareRender(*cloud, request);
        ASSERT_TRUE(prepared) << path << ": " << prepared.error();
        render_cpu::StochasticRenderer renderer(prepared->buffer);
        const ImageRGB image = renderer.Render(prepared->frame);
        const spbr::SubsetSums sums = renderer.Sums();
        double luminance = 0;
        std::size_t covered = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (sums.values[4 * (std::size_t(y) * std::size_t(image.width) + std::size_t(x)) + 3] > 0)
                    luminance += Luminance(image, x, y), ++covered;
        ASSERT_GT(covered, 1000u) << path;
        luminance /= double(covered);
        std::printf("%s: %zu points, colour %s, point size %g px, %zu object pixels, mean luminance %.3f\n",
                    path.filename().string().c_str(), prepared->report.points,
                    std::string(Name(prepared->report.colour)).c_str(), prepared->report.pointSizePx, covered, luminance);
        // Black today for the zero-RGB and constant-intensity scans; a lit grey or a
        // colour scan's object pixels average well above 0.02 (5 of 255).
        EXPECT_GT(luminance, 0.02) << path;
        ++rendered;
    }
    EXPECT_GT(rendered, 0);
}

}  // namespace
}  // namespace lucent::pipelines
