#include "RenderOnRanks.h"

#include <chrono>

#include <fmt/core.h>

#include "Ranks.h"
#include "lucent/core/Check.h"
#include "lucent/pipelines/SubsetShares.h"

namespace lucent::cli {

Result<pipelines::RenderResult> RenderOnRanks(PointCloud cloud, const pipelines::RenderRequest& request,
                                              const pipelines::JobControl& job, std::vector<std::size_t> inputEnds) {
    const Ranks& ranks = ThisProcess();
    const pipelines::SubsetShare mine = pipelines::EvenShare(request.repeat, ranks.rank, ranks.count);
    const pipelines::SubsetShare last = pipelines::EvenShare(request.repeat, ranks.count - 1, ranks.count);
    job.Note(fmt::format("{} rank{}, {} thread{} each: every rank prepares the whole cloud, then renders its {}{} of "
                         "the {} subsets",
                         ranks.count, ranks.count == 1 ? "" : "s", request.threads, request.threads == 1 ? "" : "s",
                         mine.end - mine.begin, last.end - last.begin == mine.end - mine.begin
                             ? "" : fmt::format(" (or {})", last.end - last.begin),
                         request.repeat));
    auto share = pipelines::RenderShare(std::move(cloud), request, mine, job, std::move(inputEnds));
    LUCENT_TRY(Agree(share));
    const auto start = std::chrono::steady_clock::now();
    spbr::SubsetSums& sums = share->sums;
    SumToRoot(sums.values);
    // Each subset drawn by exactly one rank: the shares are disjoint and cover [0, L_R).
    std::vector<std::uint32_t> drawnBy(sums.drawn.begin(), sums.drawn.end());
    SumToRoot(drawnBy);
    const std::uint64_t draws = SumToRoot(std::uint64_t(share->report.draws));
    const double sumSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    job.Note(fmt::format("sums added on rank 0 in {:.2f} s ({:.1f} MB from each rank)", sumSeconds,
                         double(sums.values.size() * sizeof(std::uint32_t)) / 1e6));
    pipelines::RenderResult result{ImageRGB(), share->report};
    if (!ranks.Root()) return result;
    for (std::size_t j = 0; j < drawnBy.size(); ++j) {
        LUCENT_CHECK(drawnBy[j] == 1);
        sums.drawn[j] = true;
    }
    result.report.draws = std::size_t(draws);
    result.image = pipelines::ImageOfShares(sums, request, result.report);
    result.report.secondsRender += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace lucent::cli
