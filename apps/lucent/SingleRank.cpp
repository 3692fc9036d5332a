// Ranks.h in a build without MPI: the one process is rank 0 of 1, so every collective
// call has nothing to exchange.
#include "Ranks.h"

namespace lucent::cli {

RankSession::RankSession(int&, char**&) {}
RankSession::~RankSession() = default;

const Ranks& ThisProcess() {
    static const Ranks single;
    return single;
}

const pipelines::RankGroup& WorldRanks() {
    static const pipelines::OneRank one;
    return one;
}

int ThreadsPerRank() { return 0; }  // all cores, as without ranks

Result<void> Agree(const Result<void>& local) { return local; }
Result<void> AgreeOnFingerprint(std::uint64_t, bool, const char*) { return {}; }
void SumToRoot(std::span<std::uint32_t>) {}
std::uint64_t SumToRoot(std::uint64_t value) { return value; }
void GatherToRoot(std::span<float>, std::span<const std::size_t>) {}

}  // namespace lucent::cli
