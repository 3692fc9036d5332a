#pragma once
// A photograph as the background of a render (--bg-image), so the transparent model sits
// in its photographed surroundings: Eq. 6 with C_bg taken per pixel from the photo
// (spbr::FrameSettings::backgroundImage), fitted to the image by one of three rules:
//   cover    scaled by one factor until it covers the whole image, centred, the excess
//            cropped (the default: nothing distorted and no bars)
//   contain  scaled by one factor until it fits inside the image, centred; the bars
//            beside it take the uniform background (--bg)
//   stretch  scaled to the image's width and height independently
// and darkened by bg_dim: C_bg = (1 - bg_dim) x photo, so a busy photo recedes behind
// the model. Photo values are byte / 255, linear, as Lucent treats every colour.
//
// Resampling: bilinear between photo pixel centres, averaged over n x n samples per image
// pixel when the photo is n times larger or more (a box filter, so a 24 MP photo shrunk to
// a 1024 px figure does not alias). A photo already at the image size under cover or
// stretch is taken pixel for pixel, unchanged.
//
// Memory: the photo at 3 bytes per pixel; a fitted region 12 bytes per pixel.
#include <filesystem>
#include <string_view>

#include <Eigen/Core>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/io/PhotoFile.h"

namespace lucent::pipelines {

enum class BackgroundFit { Cover, Contain, Stretch };

Result<BackgroundFit> ParseBackgroundFit(std::string_view text);  // cover | contain | stretch; errors name bg_fit
std::string_view Name(BackgroundFit fit);

// A photo and where it lies on an image of width x height pixels.
class PhotoBackground {
public:
    // Reads the photo (errors are one line naming it, prefixed "bg_image: ").
    static Result<PhotoBackground> Load(const std::filesystem::path& path, BackgroundFit fit, double dim,
                                        const Eigen::Vector3f& fill, int width, int height);
    PhotoBackground(io::PhotoRGB8 photo, BackgroundFit fit, double dim, const Eigen::Vector3f& fill, int width,
                    int height);

    // C_bg for the pixels [x0, x0 + w) x [y0, y0 + h) of the image, a function of each
    // pixel's own position only (so the tiles of a print join seamlessly).
    ImageRGB Region(int x0, int y0, int w, int h, int threads = 0) const;
    const io::PhotoRGB8& Photo() const { return photo_; }

private:
    // One axis of the fit: photo coordinate u = (x + 0.5 - offset) * scale - 0.5 of image
    // pixel x's centre; `samples` per pixel along it.
    struct Axis {
        double offset = 0, scale = 1;
        int samples = 1;
        int photoSize = 1;
        bool Inside(int x) const;  // the pixel's centre lies on the photo
    };
    static Axis MakeAxis(int imageSize, int photoSize, double imagePerPhoto);
    Eigen::Vector3d Bilinear(double u, double v) const;

    io::PhotoRGB8 photo_;
    double keep_ = 1;  // 1 - dim
    Eigen::Vector3f fill_;
    Axis x_, y_;
};

}  // namespace lucent::pipelines
