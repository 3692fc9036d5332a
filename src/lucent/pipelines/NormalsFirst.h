#pragma once
// Out of core, a render that reads normals a file lacks: the normals first, out of core
// and with the defaults of `lucent normals`, into a temporary file beside the output (or
// in --temp), which is then rendered out of core and removed. In core the render
// estimates the same normals in memory (EstimateMissingNormals), so the image is the same.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <type_traits>

#include "lucent/core/Result.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RankGroup.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

// Whether the file's points carry normals (from its first block; a text file's first
// pass settles its columns).
Result<bool> FileHasNormals(const std::filesystem::path& input);

// Whether an out-of-core render of `inputs` gets the normals first: one input (several
// would need the normals of the merged scene), a render that reads normals
// (RenderReadsNormals), and a file without them.
Result<bool> NeedsNormalsFirst(std::span<const std::filesystem::path> inputs, const RenderRequest& request);

// Estimates the normals `input` lacks, out of core, into a temporary file (LAS where the
// input is LAS or LAZ, whose positions, origin and offsets, it keeps; else PLY, whose
// reader chooses the origin as the text and PLY readers do), calls render(that file),
// and removes the file on every way out.
// With `ranks` (collective; NormalsFirstOnRanks holds): the ranks split the normals as
// EstimateNormalsOutOfCore does on ranks, into one temporary PLY (rank 0's, beside the
// output or in --temp, where every rank can read it), which render then streams.
Result<void> WithNormalsFirst(const std::filesystem::path& input, const RenderRequest& request, const MemoryPlan& plan,
                              const JobControl& job,
                              const std::function<Result<void>(const std::filesystem::path&)>& render,
                              const RankGroup* ranks = nullptr);

// Whether ranks can split the normals of `input` for a render (WithNormalsFirst with
// ranks): two or more ranks, a PLY or text file (ranks write normals as PLY only, and a
// PLY of a LAS file's points has another origin, so another image), enough records each.
bool NormalsFirstOnRanks(const std::filesystem::path& input, const RankGroup* ranks);

// WithNormalsFirst for a render that returns a value (a Result<T>): that result.
template <class Render>
std::invoke_result_t<Render&, const std::filesystem::path&> WithNormalsFirstReturning(
    const std::filesystem::path& input, const RenderRequest& request, const MemoryPlan& plan, const JobControl& job,
    Render&& render, const RankGroup* ranks = nullptr) {
    std::optional<std::invoke_result_t<Render&, const std::filesystem::path&>> rendered;
    LUCENT_TRY(WithNormalsFirst(
        input, request, plan, job,
        [&](const std::filesystem::path& withNormals) -> Result<void> {
            rendered.emplace(render(withNormals));
            if (!*rendered) return Fail(rendered->error());
            return {};
        },
        ranks));
    return std::move(*rendered);
}

}  // namespace lucent::pipelines
