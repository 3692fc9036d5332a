#include "lucent/pipelines/TiledPrint.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <memory>
#include <optional>

#include <fmt/core.h>

#include "lucent/io/FilePaths.h"
#include "lucent/io/PngFile.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::pipelines {

Result<TiledPrintReport> RenderTiledPrint(PointCloud cloud, const RenderRequest& r, const std::filesystem::path& png,
                                          const JobControl& job, std::vector<std::size_t> inputEnds,
                                          const std::function<Result<void>(const RenderReport&)>& beforeRendering) {
    LUCENT_TRY(Validate(r));
    if (!r.tileSize) return Fail("tile_size: a tiled print needs a tile size");
    if (io::LowerExtension(png) != ".png") return Fail(png.string() + ": a tiled print is written as a .png");
    std::optional<PhotoBackground> photo;  // before the cloud's preparation: a bad photo fails fast
    if (!r.bgImage.empty()) {
        auto loaded = PhotoBackground::Load(r.bgImage, r.bgFit, r.bgDim, r.background, r.width, r.height);
        if (!loaded) return Fail(loaded.error());
        photo = std::move(*loaded);
    }
    auto preparedCloud = PrepareCloud(std::move(cloud), r, job, std::move(inputEnds));
    if (!preparedCloud) return Fail(preparedCloud.error());  // not LUCENT_TRY: it would copy
    auto prepared = PrepareRender(*preparedCloud, r, job);
    if (!prepared) return Fail(prepared.error());
    *preparedCloud = PreparedCloud();  // the buffer holds everything the renderer reads

    TiledPrintReport out;
    out.render = prepared->report;
    out.render.renderer = "cpu";
    if (beforeRendering) LUCENT_TRY(beforeRendering(out.render));
    const auto start = std::chrono::steady_clock::now();
    render_cpu::StochasticRenderer renderer(prepared->buffer);
    const spbr::SplatBuffer& buffer = prepared->buffer;
    const TileDrawer draw = [&](const spbr::FrameSettings& tileFrame, const ProgressFn& progress, ImageRGB& image) {
        renderer.Begin(tileFrame);
        renderer.RenderSubsets(buffer.subsetBegin, buffer.subsetEnd - buffer.subsetBegin, progress, job.cancel);
        if (IsCancelled(job.cancel)) return Result<void>(Fail("cancelled"));
        renderer.Resolve(image);
        return Result<void>();
    };
    LUCENT_TRY(WriteTiledPrint(r, png, prepared->frame, photo, draw, job, out));
    out.render.secondsRender = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

Result<void> WriteTiledPrint(const RenderRequest& r, const std::filesystem::path& png, const spbr::FrameSettings& whole,
                             const std::optional<PhotoBackground>& photo, const TileDrawer& draw, const JobControl& job,
                             TiledPrintReport& out) {
    const int tile = *r.tileSize;
    out.tilesX = (r.width + tile - 1) / tile, out.tilesY = (r.height + tile - 1) / tile;
    const std::size_t rowBytes = std::size_t(r.width) * 3;
    // Two bands: zlib compresses one (on its own thread: it is serial, about a fifth of a
    // print's time) while the tiles of the next are rendered.
    std::vector<std::uint8_t> bands[2];
    for (auto& band : bands) band.resize(rowBytes * std::size_t(std::min(tile, r.height)));
    out.bandBytes = 2 * bands[0].size();
    out.tileBytes = std::size_t(tile) * std::size_t(tile) * (16 + 12 + (photo ? 16 : 0));

    auto writer = io::PngRowWriter::Create(png, r.width, r.height, DescribeRender(r, out.render),
                                           out.render.resolved.dpi.value_or(0));
    if (!writer) return Fail(writer.error());
    ImageRGB image;
    const int tiles = out.tilesX * out.tilesY;
    std::future<Result<void>> writing;  // the band before this one
    const auto written = [&]() -> Result<void> { return writing.valid() ? writing.get() : Result<void>(); };
    for (int ty = 0; ty < out.tilesY; ++ty) {
        const int y0 = ty * tile, rows = std::min(tile, r.height - y0);
        std::vector<std::uint8_t>& band = bands[ty % 2];
        for (int tx = 0; tx < out.tilesX; ++tx) {
            const int x0 = tx * tile, columns = std::min(tile, r.width - x0);
            spbr::FrameSettings frame = whole;
            frame.window = {x0, y0, columns, rows};
            if (photo) frame.backgroundImage = std::make_shared<const ImageRGB>(photo->Region(x0, y0, columns, rows, r.threads));
            const int done = ty * out.tilesX + tx;
            const Result<void> drawn = draw(frame, [&](std::string_view, double fraction) {
                ReportProgress(job.progress, "rendering tiles", (done + fraction) / tiles);
            }, image);
            if (!drawn) {
                (void)written();
                return drawn;
            }
            DrawOverlays(image, r, out.render, frame.window);
            for (int y = 0; y < rows; ++y) {
                const float* src = image.rgb.data() + std::size_t(y) * std::size_t(columns) * 3;
                std::uint8_t* dst = band.data() + std::size_t(y) * rowBytes + std::size_t(x0) * 3;
                for (std::size_t i = 0; i < std::size_t(columns) * 3; ++i) dst[i] = DisplayByte(src[i]);
            }
        }
        LUCENT_TRY(written());
        writing = std::async(std::launch::async, [&writer, &band, bytes = rowBytes * std::size_t(rows)] {
            return writer->WriteRows(std::span(band.data(), bytes));
        });
    }
    LUCENT_TRY(written());
    ReportProgress(job.progress, "rendering tiles", 1.0);
    return writer->Commit();
}

}  // namespace lucent::pipelines
