#pragma once
// Stage 5 of a render on MPI ranks (issue 12 §2): each rank reads only its own records
// and sends every drawn point, as its splat with its global id, to each rank whose share
// of the subsets draws it (MPI_Alltoallv, one round per block of records: bounded by a
// block's draws). Each rank receives its draws into its in-memory SplatSpill, placed by
// source rank so that every bucket holds its points in global-id order, as one pass over
// the whole input would have written them. Not part of the stable API.
#include <span>

#include "lucent/core/Result.h"
#include "lucent/pipelines/OutOfCorePasses.h"
#include "lucent/pipelines/RankGroup.h"
#include "lucent/pipelines/SplatSpill.h"

namespace lucent::pipelines {

// Collective (every rank, with a share each: P <= repeat). `spill`: opened in memory for
// this rank's share. Leaves `in` reading every record again.
Result<void> ExchangeDraws(InputPasses& in, SplatSpill& spill, std::span<const std::uint16_t> multiplicity, int repeat,
                           std::uint64_t seed, bool colour, const RankGroup& ranks, int threads);

}  // namespace lucent::pipelines
