// A program outside Lucent's tree, built against an installed Lucent (find_package or
// pkg-config): renders a tilted square of points and checks the image.
// Usage: render_plane OUT.pfm
#include <cstdio>

#include "lucent/Version.h"
#include "lucent/io/ImageFile.h"
#include "lucent/pipelines/RenderPipeline.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: render_plane OUT.pfm\n");
        return 2;
    }
    lucent::PointCloud cloud;
    const int side = 150;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            cloud.x.push_back(float(i) / side);
            cloud.y.push_back(float(j) / side);
            cloud.z.push_back(0.3f * float(i) / side);
        }
    lucent::pipelines::RenderRequest request;
    request.width = 64, request.height = 48, request.repeat = 8;
    auto result = lucent::pipelines::RenderCloud(std::move(cloud), request);
    if (!result) {
        std::fprintf(stderr, "render_plane: %s\n", result.error().c_str());
        return 1;
    }
    const lucent::ImageRGB& image = result->image;
    const float centre = image.At(32, 24).x(), corner = image.At(0, 0).x();
    if (!(centre > 0.05f) || corner != 0.f) {
        std::fprintf(stderr, "render_plane: centre %g, corner %g: expected the square lit on black\n", centre, corner);
        return 1;
    }
    if (auto written = lucent::io::WriteImage(image, argv[1]); !written) {
        std::fprintf(stderr, "render_plane: %s\n", written.error().c_str());
        return 1;
    }
    std::printf("Lucent %s (%s): %zu points rendered, centre %.3f\n", LUCENT_VERSION_STRING, LUCENT_BUILD_OPTIONS,
                result->report.points, centre);
    return 0;
}
