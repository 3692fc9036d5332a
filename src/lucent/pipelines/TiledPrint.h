#pragma once
// Print export: an image too large to hold (20000 x 14000 and beyond) rendered in tiles
// and streamed to a PNG, equal pixel for pixel to the one image it stands for.
//
// Everything but the pixels is decided once, for the whole image: the camera (fitted to
// the whole size), the cross-section s, the point size and the multiplicities (one
// PrepareRender). s follows the preview's rule (PreviewCamera: the same view with the
// longer side at 1024 px), so a print is as opaque as the preview it was chosen from;
// its points are bigger in pixels, not denser. Each tile is a window of that camera
// (spbr::PixelWindow): the splats are projected in the whole image's pixels and only
// then offset and clipped, so a tile's pixels are the whole image's, bit for bit, and a
// photo background is fitted per tile from each pixel's place in the whole image, and the
// scale bar is laid out for the whole image and drawn into the tiles it crosses.
//
// Tiles go in bands: the tiles of one row of tiles are rendered left to right, turned
// into 8-bit rows and written; then the next band. Memory, besides the splat buffer
// (24 bytes per point): per tile pixel 16 bytes of sums + 12 of image (+ 4 of K sums and
// 12 of photo with --bg-image); per band 3 bytes x width x tile side (a 2048-pixel band
// of a 20000-pixel-wide print: 117 MiB), twice (one band is compressed while the next is
// rendered); the photo itself at 3 bytes per pixel.
// Cost: each tile projects every splat (culling is per splat), so time grows with the
// number of tiles as well as the pixels.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

struct TiledPrintReport {
    RenderReport render;
    int tilesX = 0, tilesY = 0;
    std::size_t bandBytes = 0, tileBytes = 0;  // the band's rows; one tile's sums, image and photo
};

// Draws one tile: the resolved pixels of `tileFrame` (the whole image's frame with its
// window, and the photo's region of that window where there is one) into `image`.
// `progress` takes the tile's fraction done.
using TileDrawer = std::function<Result<void>(const spbr::FrameSettings& tileFrame, const ProgressFn& progress,
                                              ImageRGB& image)>;

// The tiles of a prepared print, band by band into `png` (written atomically): each tile's
// frame is `frame` with its window, drawn by `draw`, then the overlays laid out for the
// whole image. `print.render` is the prepared report (the PNG's text); the bands' and a
// tile's bytes are filled in. RenderTiledPrint's loop, and the out-of-core print's.
Result<void> WriteTiledPrint(const RenderRequest& request, const std::filesystem::path& png,
                             const spbr::FrameSettings& frame, const std::optional<PhotoBackground>& photo,
                             const TileDrawer& draw, const JobControl& job, TiledPrintReport& print);

// Renders request (tile_size set, CPU back end) of the cloud into `png`, written
// atomically. The PNG's text is DescribeRender's, its pHYs the request's dpi. Progress
// goes over the tiles; cancel is polled per tile and within each. `beforeRendering`, when
// given, sees the prepared report (camera, s) first and may stop the job before any tile
// is drawn (the CLI's world file needs a plan).
Result<TiledPrintReport> RenderTiledPrint(PointCloud cloud, const RenderRequest& request,
                                          const std::filesystem::path& png, const JobControl& job = {},
                                          std::vector<std::size_t> inputEnds = {},
                                          const std::function<Result<void>(const RenderReport&)>& beforeRendering = {});

}  // namespace lucent::pipelines
