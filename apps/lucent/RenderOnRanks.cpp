#include "RenderOnRanks.h"

#include <algorithm>
#include <bit>
#include <chrono>

#include <fmt/core.h>

#include "Ranks.h"
#include "lucent/core/Check.h"
#include "lucent/core/Random.h"
#include "lucent/pipelines/OutOfCoreRender.h"
#include "lucent/pipelines/SubsetShares.h"

namespace lucent::cli {
namespace {

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// What every rank's preparation decides alike: points, camera, s, opacity control.
std::uint64_t FingerprintOf(const pipelines::RenderReport& r) {
    std::uint64_t h = Mix64(r.points);
    const auto add = [&](std::uint64_t v) { h = Mix64(h ^ v); };
    for (const Eigen::Vector3d* v : {&r.camera.eye, &r.camera.lookAt, &r.up, &r.lightWorld})
        for (int a = 0; a < 3; ++a) add(Bits((*v)[a]));
    add(Bits(r.crossSection)), add(Bits(r.pointSizePx)), add(Bits(r.meanMultiplicity)), add(r.edgePoints);
    add(r.estimatedNormals), add(std::uint64_t(r.colour));
    return h;
}

// The cloud as read, from a sample of at most 2^20 evenly spaced points of every column
// the renderer reads: tells apart ranks that read different files (a stale copy on one node).
std::uint64_t FingerprintOf(const PointCloud& c) {
    std::uint64_t h = Mix64(c.Size() ^ Mix64(Bits(c.origin.x()) ^ Bits(c.origin.y()) ^ Bits(c.origin.z())));
    const std::size_t stride = std::max<std::size_t>(1, c.Size() >> 20);
    const auto add = [&](const auto& column) {
        h = Mix64(h ^ column.size());
        for (std::size_t i = 0; i < column.size(); i += stride) h = Mix64(h ^ std::uint64_t(std::bit_cast<std::uint32_t>(column[i])));
    };
    add(c.x), add(c.y), add(c.z), add(c.rgba), add(c.nx), add(c.ny), add(c.nz);
    return h;
}

// Collective: the shares' sums added on rank 0, which resolves them (the others get an
// empty image). The report's draws are the sum over ranks.
Result<pipelines::RenderResult> AddSharesOnRoot(pipelines::ShareResult share, const pipelines::RenderRequest& request,
                                                const pipelines::JobControl& job, bool takesPart) {
    const Ranks& ranks = ThisProcess();
    LUCENT_TRY(AgreeOnFingerprint(FingerprintOf(share.report), takesPart, "the ranks prepared different scenes"));
    const auto start = std::chrono::steady_clock::now();
    spbr::SubsetSums& sums = share.sums;
    SumToRoot(sums.values);
    if (!sums.weights.empty()) SumToRoot(sums.weights);  // over a photo: alike on every rank
    // Each subset drawn by exactly one rank: the shares are disjoint and cover [0, L_R).
    std::vector<std::uint32_t> drawnBy(sums.drawn.begin(), sums.drawn.end());
    SumToRoot(drawnBy);
    const std::uint64_t draws = SumToRoot(std::uint64_t(share.report.draws));
    const double sumSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::uint64_t stored = SumToRoot(std::uint64_t(share.report.storedSplats));
    job.Note(fmt::format("sums added on rank 0 in {:.2f} s ({:.1f} MB from each rank); the ranks' buffers hold {} "
                         "points, {:.2f} per input point",
                         sumSeconds, double(sums.values.size() * sizeof(std::uint32_t)) / 1e6, stored,
                         share.report.points ? double(stored) / double(share.report.points) : 0.0));
    pipelines::RenderResult result{ImageRGB(), share.report};
    if (!ranks.Root()) return result;
    for (std::size_t j = 0; j < drawnBy.size(); ++j) {
        LUCENT_CHECK(drawnBy[j] == 1);
        sums.drawn[j] = true;
    }
    result.report.draws = std::size_t(draws);
    result.image = pipelines::ImageOfShares(sums, request, result.report, share.photo.get());
    result.report.secondsRender += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

std::string ShareNote(const pipelines::RenderRequest& request, const char* how) {
    const Ranks& ranks = ThisProcess();
    const pipelines::SubsetShare mine = pipelines::EvenShare(request.repeat, ranks.rank, ranks.count);
    const pipelines::SubsetShare last = pipelines::EvenShare(request.repeat, ranks.count - 1, ranks.count);
    return fmt::format("{} rank{}, {} thread{} each: {}, then renders its {}{} of the {} subsets", ranks.count,
                       ranks.count == 1 ? "" : "s", request.threads, request.threads == 1 ? "" : "s", how,
                       mine.end - mine.begin,
                       last.end - last.begin == mine.end - mine.begin ? "" : fmt::format(" (or {})", last.end - last.begin),
                       request.repeat);
}

}  // namespace

Result<pipelines::RenderResult> RenderOnRanks(PointCloud cloud, const pipelines::RenderRequest& request,
                                              const pipelines::JobControl& job, std::vector<std::size_t> inputEnds) {
    const Ranks& ranks = ThisProcess();
    const pipelines::SubsetShare mine = pipelines::EvenShare(request.repeat, ranks.rank, ranks.count);
    job.Note(ShareNote(request, "every rank prepares the whole cloud"));
    // Every rank must read the same cloud and prepare the same scene, or the sum means nothing.
    LUCENT_TRY(AgreeOnFingerprint(FingerprintOf(cloud), true, "the ranks read different clouds"));
    auto share = pipelines::RenderShare(std::move(cloud), request, mine, job, std::move(inputEnds));
    LUCENT_TRY(Agree(share));
    return AddSharesOnRoot(std::move(*share), request, job, mine.begin < mine.end);
}

Result<pipelines::RenderResult> RenderStreamedOnRanks(const std::filesystem::path& input,
                                                      const pipelines::RenderRequest& request,
                                                      const pipelines::MemoryPlan& plan, const pipelines::JobControl& job) {
    const Ranks& ranks = ThisProcess();
    const pipelines::SubsetShare mine = pipelines::EvenShare(request.repeat, ranks.rank, ranks.count);
    job.Note(ShareNote(request, "every rank streams the input and keeps only the points drawn in its subsets"));
    auto share = pipelines::RenderOutOfCoreShare(std::span(&input, 1), request, plan, mine, job, &WorldRanks());
    LUCENT_TRY(Agree(share));
    return AddSharesOnRoot(std::move(*share), request, job, mine.begin < mine.end);
}

}  // namespace lucent::cli
