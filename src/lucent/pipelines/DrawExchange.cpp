#include "lucent/pipelines/DrawExchange.h"

#include <algorithm>
#include <cstring>

#include "lucent/pipelines/SubsetShares.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::pipelines {
namespace {

struct Draw {
    std::uint64_t id;
    spbr::Splat splat;
};

}  // namespace

Result<void> ExchangeDraws(InputPasses& in, SplatSpill& spill, std::span<const std::uint16_t> multiplicity, int repeat,
                           std::uint64_t seed, bool colour, const RankGroup& ranks, int threads) {
    const std::size_t P = std::size_t(ranks.Count());
    std::vector<SubsetShare> shares(P);
    for (std::size_t d = 0; d < P; ++d) shares[d] = EvenShare(repeat, int(d), int(P));
    const InputPasses::RankRecords& split = in.Split();
    spill.PlaceBySource(multiplicity, split.idStarts, threads);
    std::vector<std::vector<Draw>> send(P);
    std::vector<std::uint64_t> ids;
    std::vector<spbr::Splat> splats;
    Result<void> placed;
    // One round: every rank says whether it still reads, sends what it has, and places
    // what it got. Ranks whose records ran out take part with nothing to send.
    const auto round = [&](bool reading) {
        std::uint64_t stillReading = reading ? 1 : 0;
        ranks.SumAll(std::span(&stillReading, 1));
        std::vector<std::vector<std::byte>> out(P);
        for (std::size_t d = 0; d < P; ++d) {
            const auto bytes = std::as_bytes(std::span(send[d]));
            out[d].assign(bytes.begin(), bytes.end());
            send[d].clear();
        }
        const std::vector<std::vector<std::byte>> got = ranks.AllToAll(out);
        for (std::size_t s = 0; s < P && placed; ++s) {
            const std::size_t n = got[s].size() / sizeof(Draw);
            ids.resize(n), splats.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                Draw d;
                std::memcpy(&d, got[s].data() + i * sizeof(Draw), sizeof(Draw));
                ids[i] = d.id, splats[i] = d.splat;
            }
            placed = spill.AddFrom(int(s), ids, splats, multiplicity);
        }
        return stillReading;
    };
    in.ReadRecords(split.first, split.end, split.firstId);
    const Result<void> read = in.Run("out of core: sending the drawn points", [&](const PointCloud& block, std::uint64_t firstId) {
        const bool normals = block.HasNormals();
        for (std::size_t i = 0; i < block.Size(); ++i) {
            const std::uint64_t id = firstId + i;
            if (id >= multiplicity.size()) return Result<void>(Fail("out of core: the input gave more points on this pass than before"));
            const int m = std::min<int>(multiplicity[std::size_t(id)], repeat);
            if (m == 0) continue;
            const int f = int(spbr::FirstSubsetOf(seed, id, repeat));
            const float normal[3] = {normals ? block.nx[i] : 0.f, normals ? block.ny[i] : 0.f, normals ? block.nz[i] : 0.f};
            const spbr::Splat splat = spbr::MakeSplat(block.x[i], block.y[i], block.z[i],
                                                      colour ? block.rgba[i] : PackRgb(200, 200, 200),
                                                      normals ? normal : nullptr, id);
            for (std::size_t d = 0; d < P; ++d)
                if (DrawnIn(m, f, repeat, shares[d].begin, shares[d].end)) send[d].push_back({id, splat});
        }
        round(true);
        return Result<void>();
    });
    for (std::size_t d = 0; d < P; ++d) send[d].clear();  // a failed read sends no more
    while (round(false) > 0) {
    }
    in.ReadWhole();
    LUCENT_TRY(ranks.Agree(read));
    LUCENT_TRY(ranks.Agree(placed));
    return spill.Finish();
}

}  // namespace lucent::pipelines
