// Ranks.h over MPI (OpenMPI from Debian, or any MPI-3 library). Counts travel as int in
// MPI, so large arrays go in chunks of kChunk elements.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <fmt/core.h>

#include "Ranks.h"
#include "lucent/core/Check.h"

namespace lucent::cli {
namespace {

constexpr std::size_t kChunk = std::size_t(1) << 26;  // elements per message: 256 MB of 32-bit values

Ranks world;
bool initialised = false;

bool StartedByMpirun() { return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr; }

// Last resort: an exception nothing caught (std::bad_alloc, say) on one rank would leave
// the others waiting in their next collective call; MPI_Abort ends every rank.
[[noreturn]] void AbortAllRanks() {
    std::string what = "an uncaught exception";
    try {
        if (auto e = std::current_exception()) std::rethrow_exception(e);
    } catch (const std::exception& e) {
        what = e.what();
    } catch (...) {
    }
    fmt::print(stderr, "lucent: rank {}: stopped ({}); ending every rank\n", world.rank, what);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    std::abort();
}

}  // namespace

RankSession::RankSession(int& argc, char**& argv) {
    if (!StartedByMpirun()) return;
    MPI_Init(&argc, &argv);  // fails fatally (MPI_ERRORS_ARE_FATAL) with MPI's own message
    initialised = true;
    world.mpi = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world.count);
    MPI_Comm node;  // the ranks that share this node's memory
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world.rank, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &world.onNode);
    MPI_Comm_free(&node);
    std::set_terminate(AbortAllRanks);
}

RankSession::~RankSession() {
    if (initialised) MPI_Finalize();
}

const Ranks& ThisProcess() { return world; }

int ThreadsPerRank() {
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    const int nodeCores = online > 0 ? int(online) : 1;
    cpu_set_t mask;
    const int allowed = sched_getaffinity(0, sizeof(mask), &mask) == 0 ? CPU_COUNT(&mask) : nodeCores;
    return std::max(1, std::min(allowed, nodeCores / std::max(1, world.onNode)));
}

Result<void> Agree(const Result<void>& local) {
    if (!world.mpi) return local;
    int firstFailing = local ? world.count : world.rank;
    MPI_Allreduce(MPI_IN_PLACE, &firstFailing, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (firstFailing == world.count) return {};
    int failures = local ? 0 : 1;
    MPI_Allreduce(MPI_IN_PLACE, &failures, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    std::string message = local ? std::string() : local.error();
    unsigned long long length = message.size();
    MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, firstFailing, MPI_COMM_WORLD);
    message.resize(std::size_t(length));
    MPI_Bcast(message.data(), int(length), MPI_CHAR, firstFailing, MPI_COMM_WORLD);
    if (failures < world.count) message = fmt::format("rank {}: {}", firstFailing, message);
    return Fail(std::move(message));
}

Result<void> AgreeOnFingerprint(std::uint64_t fingerprint, bool takesPart, const char* what) {
    if (!world.mpi) return {};
    std::uint64_t range[2] = {takesPart ? fingerprint : UINT64_MAX, takesPart ? ~fingerprint : UINT64_MAX};  // min, ~max
    MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    if (range[0] == ~range[1] || range[0] == UINT64_MAX) return {};
    return Fail(fmt::format("{} (do the inputs or options differ between ranks?)", what));
}

void SumToRoot(std::span<std::uint32_t> values) {
    if (!world.mpi) return;
    for (std::size_t at = 0; at < values.size(); at += kChunk) {
        const int count = int(std::min(kChunk, values.size() - at));
        if (world.Root())
            MPI_Reduce(MPI_IN_PLACE, values.data() + at, count, MPI_UINT32_T, MPI_SUM, 0, MPI_COMM_WORLD);
        else
            MPI_Reduce(values.data() + at, nullptr, count, MPI_UINT32_T, MPI_SUM, 0, MPI_COMM_WORLD);
    }
}

std::uint64_t SumToRoot(std::uint64_t value) {
    if (!world.mpi) return value;
    std::uint64_t sum = 0;
    MPI_Reduce(&value, &sum, 1, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    return world.Root() ? sum : value;
}

namespace {

// pipelines::RankGroup over MPI_COMM_WORLD. The samples it gathers are small (at most a
// few MB a rank); the positions it broadcasts go in pieces of kChunk bytes at most.
class WorldGroup final : public pipelines::RankGroup {
public:
    int Rank() const override { return world.rank; }
    int Count() const override { return world.count; }
    Result<void> Agree(const Result<void>& local) const override { return cli::Agree(local); }
    void SumAll(std::span<std::uint64_t> values) const override {
        if (!world.mpi) return;
        for (std::size_t at = 0; at < values.size(); at += kChunk)
            MPI_Allreduce(MPI_IN_PLACE, values.data() + at, int(std::min(kChunk, values.size() - at)), MPI_UINT64_T,
                          MPI_SUM, MPI_COMM_WORLD);
    }
    void MaxAll(std::span<float> values) const override {
        if (!world.mpi) return;
        for (std::size_t at = 0; at < values.size(); at += kChunk)
            MPI_Allreduce(MPI_IN_PLACE, values.data() + at, int(std::min(kChunk, values.size() - at)), MPI_FLOAT,
                          MPI_MAX, MPI_COMM_WORLD);
    }
    std::vector<std::byte> GatherAll(std::span<const std::byte> mine) const override {
        if (!world.mpi) return {mine.begin(), mine.end()};
        LUCENT_CHECK(mine.size() < kChunk);
        int size = int(mine.size());
        std::vector<int> sizes(std::size_t(world.count)), starts(std::size_t(world.count), 0);
        MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
        std::size_t total = 0;
        for (std::size_t r = 0; r < sizes.size(); ++r) starts[r] = int(total), total += std::size_t(sizes[r]);
        LUCENT_CHECK(total < std::size_t(INT32_MAX));
        std::vector<std::byte> all(total);
        MPI_Allgatherv(mine.data(), size, MPI_BYTE, all.data(), sizes.data(), starts.data(), MPI_BYTE, MPI_COMM_WORLD);
        return all;
    }
    std::vector<std::vector<std::byte>> AllToAll(const std::vector<std::vector<std::byte>>& toEach) const override {
        if (!world.mpi) return toEach;
        const std::size_t P = std::size_t(world.count);
        std::vector<int> sendCounts(P), sendStarts(P), receiveCounts(P), receiveStarts(P);
        std::vector<std::byte> out;
        for (std::size_t d = 0; d < P; ++d) {
            LUCENT_CHECK(out.size() + toEach[d].size() < std::size_t(INT32_MAX));
            sendStarts[d] = int(out.size()), sendCounts[d] = int(toEach[d].size());
            out.insert(out.end(), toEach[d].begin(), toEach[d].end());
        }
        MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, MPI_COMM_WORLD);
        std::size_t total = 0;
        for (std::size_t s = 0; s < P; ++s) receiveStarts[s] = int(total), total += std::size_t(receiveCounts[s]);
        LUCENT_CHECK(total < std::size_t(INT32_MAX));
        std::vector<std::byte> in(total);
        MPI_Alltoallv(out.data(), sendCounts.data(), sendStarts.data(), MPI_BYTE, in.data(), receiveCounts.data(),
                      receiveStarts.data(), MPI_BYTE, MPI_COMM_WORLD);
        std::vector<std::vector<std::byte>> bySource(P);
        for (std::size_t s = 0; s < P; ++s)
            bySource[s].assign(in.begin() + receiveStarts[s], in.begin() + receiveStarts[s] + receiveCounts[s]);
        return bySource;
    }
    void Broadcast(std::span<std::byte> bytes, int root) const override {
        if (!world.mpi) return;
        for (std::size_t at = 0; at < bytes.size(); at += kChunk)
            MPI_Bcast(bytes.data() + at, int(std::min(kChunk, bytes.size() - at)), MPI_BYTE, root, MPI_COMM_WORLD);
    }
};

}  // namespace

const pipelines::RankGroup& WorldRanks() {
    static const WorldGroup group;
    return group;
}

void GatherToRoot(std::span<float> column, std::span<const std::size_t> begins) {
    if (!world.mpi) return;
    const auto transfer = [&](int rank, bool receive) {
        for (std::size_t at = begins[std::size_t(rank)]; at < begins[std::size_t(rank) + 1]; at += kChunk) {
            const int count = int(std::min(kChunk, begins[std::size_t(rank) + 1] - at));
            if (receive) MPI_Recv(column.data() + at, count, MPI_FLOAT, rank, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            else MPI_Send(column.data() + at, count, MPI_FLOAT, 0, 0, MPI_COMM_WORLD);
        }
    };
    if (!world.Root()) return transfer(world.rank, false);
    for (int r = 1; r < world.count; ++r) transfer(r, true);
}

}  // namespace lucent::cli
