#pragma once
// The processes a command runs as: this one alone, or the P ranks of an MPI job when the
// build has MPI (LUCENT_MPI, MpiRanks.cpp) and mpirun started the process. Run plainly,
// the same binary never initialises MPI and is the one-process program (SingleRank.cpp
// is that program in a build without MPI).
//
// Calls marked collective are made by every rank in the same order. A rank that fails
// between two of them says so through Agree, so no rank waits for one that stopped;
// a rank that dies (a signal, std::terminate) ends the job through mpirun / MPI_Abort.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "lucent/core/Result.h"
#include "lucent/pipelines/RankGroup.h"

namespace lucent::cli {

struct Ranks {
    int rank = 0, count = 1;
    int onNode = 1;    // ranks on this rank's node (OMPI_COMM_WORLD_LOCAL_SIZE)
    bool mpi = false;  // started by mpirun (with -np 1 too)
    bool Root() const { return rank == 0; }
};

// For main: MPI_Init when mpirun started the process (OMPI_COMM_WORLD_SIZE or PMIX_RANK
// in the environment), MPI_Finalize when it goes out of scope. One per process.
class RankSession {
public:
    RankSession(int& argc, char**& argv);
    ~RankSession();
    RankSession(const RankSession&) = delete;
    RankSession& operator=(const RankSession&) = delete;
};

// This process's place; {0, 1} outside mpirun.
const Ranks& ThisProcess();
// The same ranks for the pipelines' collective steps (pipelines/RankGroup.h).
const pipelines::RankGroup& WorldRanks();

// Threads for this rank when --threads is 0: the cores its affinity mask allows (mpirun
// binds ranks to cores by default), at most the node's cores / ranks on the node.
int ThreadsPerRank();

// Collective: every rank passes its own outcome and all get the same one, the error of
// the lowest failing rank ("rank K: ..." when not every rank failed).
Result<void> Agree(const Result<void>& local);

template <class T>
Result<void> Agree(const Result<T>& local) {
    return Agree(local ? Result<void>() : Result<void>(Fail(local.error())));
}

// Collective: fails on every rank unless all ranks that take part passed the same
// `fingerprint` (a hash of what they computed alike); `what` is the message's start
// ("the ranks read different clouds").
// A rank with nothing to compare passes takesPart = false.
Result<void> AgreeOnFingerprint(std::uint64_t fingerprint, bool takesPart, const char* what);

// Under mpirun a job that holds the whole cloud on every rank (`why`: the reason it is
// not streamed) and whose memory plan (`plan`, as the pipeline describes it) needs out of
// core is refused. Not collective.
inline Result<void> PlanFitsRanks(bool outOfCore, const std::string& plan, const std::string& why) {
    if (!ThisProcess().mpi || !outOfCore) return {};
    return Fail(plan + "; under mpirun this job holds the whole cloud on every rank (" + why +
                "): run it as one process, or give each rank more memory");
}

// Collective: adds every rank's `values` into rank 0's (exact: integers, any order);
// the other ranks' values are left as they were.
void SumToRoot(std::span<std::uint32_t> values);
// Collective: the sum over ranks on rank 0, the rank's own value elsewhere.
std::uint64_t SumToRoot(std::uint64_t value);

// Collective: rank r holds its share [begins[r], begins[r + 1]) of `column` (the same
// size on every rank); rank 0 receives every share into place. begins: count + 1 entries.
void GatherToRoot(std::span<float> column, std::span<const std::size_t> begins);

}  // namespace lucent::cli
