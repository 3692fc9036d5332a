#include "lucent/pipelines/SubsetShares.h"

#include <algorithm>
#include <chrono>

#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::pipelines {

SubsetShare EvenShare(int repeat, int part, int parts) {
    const int base = repeat / parts, extra = repeat % parts;
    const int begin = part * base + std::min(part, extra);
    return {begin, begin + base + (part < extra ? 1 : 0)};
}

spbr::SubsetSums EmptySums(const RenderRequest& request) {
    return spbr::SubsetSums(request.width, request.height, request.repeat, !request.bgImage.empty());
}

Result<ShareResult> RenderShare(PointCloud cloud, const RenderRequest& request, SubsetShare share,
                                const JobControl& job, std::vector<std::size_t> inputEnds) {
    LUCENT_TRY(Validate(request));
    if (request.backend != Backend::Cpu) return Fail("backend: a render split by subset runs on the CPU back end");
    // Not yet: a print renders in tiles.
    if (request.tileSize) return Fail("tile_size: a render split by subset is not printed in tiles yet");
    ShareResult result;
    if (share.end > 0 && share.begin >= share.end) {  // more parts than subsets: nothing to draw
        result.sums = EmptySums(request);
        return result;
    }
    auto preparedCloud = PrepareCloud(std::move(cloud), request, job, std::move(inputEnds));
    if (!preparedCloud) return Fail(preparedCloud.error());  // not LUCENT_TRY: it would copy
    auto prepared = PrepareRender(*preparedCloud, request, job, share);
    if (!prepared) return Fail(prepared.error());  // not LUCENT_TRY: it would copy
    *preparedCloud = PreparedCloud();  // the buffer holds everything the renderer reads
    result.report = prepared->report;
    result.photo = prepared->frame.backgroundImage;
    const auto start = std::chrono::steady_clock::now();
    render_cpu::StochasticRenderer cpu(prepared->buffer);
    cpu.Begin(prepared->frame);
    const spbr::SplatBuffer& buffer = prepared->buffer;
    cpu.RenderSubsets(buffer.subsetBegin, buffer.subsetEnd - buffer.subsetBegin, job.progress, job.cancel);
    if (IsCancelled(job.cancel)) return Fail("cancelled");
    result.sums = cpu.Sums();
    result.report.draws = cpu.Stats().draws;
    result.report.renderer = "cpu";
    result.report.secondsRender = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

ImageRGB ImageOfShares(const spbr::SubsetSums& total, const RenderRequest& request, const RenderReport& report,
                       const ImageRGB* photo) {
    ImageRGB image = spbr::Resolve(total, report.resolved.background, request.threads, photo);
    DrawOverlays(image, request, report);
    return image;
}

}  // namespace lucent::pipelines
