#include "lucent/io/laz/Point14V3.h"

#include <cstdlib>

namespace lucent::io::laz {
namespace {

// The x/y median context (0..5) of a point with return number r of n returns. A format
// constant of LASzip's: the proper pairs (r <= n <= 15) spread over six contexts, odd
// pairs (r > n, zero counts) given their own.
constexpr std::uint8_t kReturnMap[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5}, {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3}, {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};

// The z context: how far the return is from the last, capped at 7.
inline unsigned ReturnLevel(unsigned n, unsigned r) { return std::min(unsigned(std::abs(int(n) - int(r))), 7u); }
// First (1), last (2), single (3) or intermediate (0) return.
inline unsigned ReturnPosition(unsigned n, unsigned r) { return (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u); }
// Contexts of y and z from the magnitude classes of the coordinates before them.
inline unsigned YContext(unsigned n, unsigned kx) { return (n == 1) + (kx < 20 ? (kx & ~1u) : 20); }
inline unsigned ZContext(unsigned n, unsigned kxy) { return (n == 1) + (kxy < 18 ? (kxy & ~1u) : 18); }

// A model made on first use in a lazily filled table, fresh (Init) for each chunk.
template <std::size_t N>
struct LazyModels {
    std::array<std::unique_ptr<SymbolModel>, N> models;
    std::uint32_t symbols;
    explicit LazyModels(std::uint32_t s) : symbols(s) {}
    SymbolModel& operator[](std::size_t i) {
        if (!models[i]) models[i] = std::make_unique<SymbolModel>(symbols);
        return *models[i];
    }
    void Init() {
        for (auto& m : models)
            if (m) m->Init();
    }
};

}  // namespace

// One scanner channel's last point and models.
struct Point14V3::Channel {
    Point14Record last;
    // Layer 0.
    std::array<SymbolModel, 8> changedValues{SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128),
                                             SymbolModel(128), SymbolModel(128), SymbolModel(128), SymbolModel(128)};
    SymbolModel scannerChannel{3};
    LazyModels<16> numberOfReturns{16}, returnNumber{16};
    SymbolModel returnNumberGpsSame{13};
    IntegerCompressor dx{32, 2}, dy{32, 22};
    std::array<StreamingMedian5, 12> xMedian, yMedian;
    // Layers 1-8.
    IntegerCompressor z{32, 20};
    std::array<std::int32_t, 8> lastZ{};
    LazyModels<64> classification{256}, flags{64}, userData{256};
    IntegerCompressor intensity{16, 4};
    std::array<std::uint16_t, 8> lastIntensity{};
    IntegerCompressor scanAngle{16, 2};
    IntegerCompressor pointSourceId{16};
    GpsTimeCoder gpsTime{false};

    void Init(const Point14Record& from) {
        last = from;
        last.gpsTimeChanged = false;
        for (auto& m : changedValues) m.Init();
        scannerChannel.Init();
        numberOfReturns.Init();
        returnNumber.Init();
        returnNumberGpsSame.Init();
        dx.Init();
        dy.Init();
        for (auto& m : xMedian) m.Init();
        for (auto& m : yMedian) m.Init();
        z.Init();
        lastZ.fill(from.z);
        classification.Init();
        flags.Init();
        userData.Init();
        intensity.Init();
        lastIntensity.fill(from.intensity);
        scanAngle.Init();
        pointSourceId.Init();
        gpsTime.Init(from.gpsTime);
    }
};

Point14V3::Point14V3() = default;
Point14V3::~Point14V3() = default;

Point14V3::Channel& Point14V3::StartChannel(unsigned c, const Point14Record& from) {
    if (!channels_[c]) channels_[c] = std::make_unique<Channel>();
    channels_[c]->Init(from);
    used_[c] = true;
    return *channels_[c];
}

void Point14V3::StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                            std::span<const bool> skip) {
    Point14Record p = Point14Record::Load(first);
    // Skipped fields are zero in every record of the chunk, the first included.
    if (skip[kZ]) p.z = 0;
    if (skip[kClassification]) p.classification = 0;
    if (skip[kFlags]) p.SetFlags(0);
    if (skip[kIntensity]) p.intensity = 0;
    if (skip[kScanAngle]) p.scanAngle = 0;
    if (skip[kUserData]) p.userData = 0;
    if (skip[kPointSource]) p.pointSourceId = 0;
    if (skip[kGpsTime]) p.gpsTime = 0;
    p.Store(first);
    for (std::size_t i = 0; i < kLayers; ++i) {
        decode_[i] = i == kXy || (!skip[i] && !layers[i].empty());
        dec_[i].Start(layers[i]);
    }
    used_.fill(false);
    current_ = p.channel;
    StartChannel(current_, p);
}

bool Point14V3::Failed() const {
    for (std::size_t i = 0; i < kLayers; ++i)
        if (decode_[i] && (dec_[i].Failed() || dec_[i].Overrun())) return true;
    return false;
}

void Point14V3::DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) DecodePoint(records + i * stride);
}

inline void Point14V3::DecodePoint(std::uint8_t* record) {
    ArithmeticDecoder& xy = dec_[kXy];
    Channel* c = channels_[current_].get();
    {
        const Point14Record& last = c->last;
        const unsigned lpr = ReturnPosition(last.numberOfReturns, last.returnNumber) + (last.gpsTimeChanged ? 4 : 0);
        const std::uint32_t changed = xy.DecodeSymbol(c->changedValues[lpr]);
        if (changed & 64) {
            const unsigned channel = (current_ + xy.DecodeSymbol(c->scannerChannel) + 1) & 3;
            Channel* next = used_[channel] ? channels_[channel].get() : &StartChannel(channel, c->last);
            current_ = channel;
            c = next;
            c->last.channel = std::uint8_t(channel);
        }
        Point14Record& p = c->last;
        const bool gpsChanged = changed & 16;
        const unsigned lastN = p.numberOfReturns, lastR = p.returnNumber;
        unsigned n = lastN;
        if (changed & 4) n = xy.DecodeSymbol(c->numberOfReturns[lastN]);
        // The return number: the same, one up, one down (by a table, since which is as
        // random as the returns), or coded.
        static constexpr std::uint8_t kReturnStep[4] = {0, 1, 15, 0};
        unsigned r = (lastR + kReturnStep[changed & 3]) & 15;
        if ((changed & 3) == 3)
            r = gpsChanged ? xy.DecodeSymbol(c->returnNumber[lastR])
                           : (lastR + xy.DecodeSymbol(c->returnNumberGpsSame) + 2) & 15;
        p.numberOfReturns = std::uint8_t(n);
        p.returnNumber = std::uint8_t(r);
        const unsigned m = (unsigned(kReturnMap[n][r]) << 1) | unsigned(gpsChanged);
        const unsigned cpr = ReturnPosition(n, r);

        const std::int32_t dx = c->dx.Decompress(xy, c->xMedian[m].Get(), n == 1);
        p.x = std::int32_t(std::uint32_t(p.x) + std::uint32_t(dx));
        c->xMedian[m].Add(dx);
        const std::int32_t dy = c->dy.Decompress(xy, c->yMedian[m].Get(), YContext(n, c->dx.K()));
        p.y = std::int32_t(std::uint32_t(p.y) + std::uint32_t(dy));
        c->yMedian[m].Add(dy);

        if (decode_[kZ]) {
            const unsigned l = ReturnLevel(n, r);
            p.z = c->z.Decompress(dec_[kZ], c->lastZ[l], ZContext(n, (c->dx.K() + c->dy.K()) / 2));
            c->lastZ[l] = p.z;
        }
        if (decode_[kClassification]) {
            const unsigned ccc = ((p.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
            p.classification = std::uint8_t(dec_[kClassification].DecodeSymbol(c->classification[ccc]));
        }
        if (decode_[kFlags]) p.SetFlags(dec_[kFlags].DecodeSymbol(c->flags[p.Flags()]));
        if (decode_[kIntensity]) {
            const unsigned k = (cpr << 1) | unsigned(gpsChanged);
            p.intensity = std::uint16_t(c->intensity.Decompress(dec_[kIntensity], c->lastIntensity[k], cpr));
            c->lastIntensity[k] = p.intensity;
        }
        if (decode_[kScanAngle] && (changed & 8))
            p.scanAngle = std::int16_t(std::uint16_t(c->scanAngle.Decompress(dec_[kScanAngle], p.scanAngle, gpsChanged)));
        if (decode_[kUserData]) p.userData = std::uint8_t(dec_[kUserData].DecodeSymbol(c->userData[p.userData / 4u]));
        if (decode_[kPointSource] && (changed & 32))
            p.pointSourceId = std::uint16_t(c->pointSourceId.Decompress(dec_[kPointSource], p.pointSourceId, 0));
        if (decode_[kGpsTime] && gpsChanged) p.gpsTime = c->gpsTime.Decode(dec_[kGpsTime]);
        p.Store(record);
        p.gpsTimeChanged = gpsChanged;
    }
}

void Point14V3::StartEncode(const std::uint8_t* first) {
    const Point14Record p = Point14Record::Load(first);
    for (std::size_t i = 0; i < kLayers; ++i) {
        out_[i].clear();
        enc_[i].emplace(out_[i]);
    }
    changed_.fill(false);
    changed_[kXy] = changed_[kZ] = true;  // LASzip always writes these two
    used_.fill(false);
    current_ = p.channel;
    StartChannel(current_, p);
}

void Point14V3::EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) EncodePoint(Point14Record::Load(records + i * stride));
}

void Point14V3::EncodePoint(const Point14Record& p) {
    ArithmeticEncoder& xy = *enc_[kXy];
    Channel* c = channels_[current_].get();
    const Point14Record& before = c->last;
    const unsigned lpr = ReturnPosition(before.numberOfReturns, before.returnNumber) + (before.gpsTimeChanged ? 4 : 0);
    // Changes are judged against the last point of the point's own channel, when it has one.
    const unsigned channel = p.channel;
    const Point14Record& last = channel != current_ && used_[channel] ? channels_[channel]->last : before;
    const bool pointSourceChanged = p.pointSourceId != last.pointSourceId;
    const bool gpsChanged = p.gpsTime != last.gpsTime;  // bit patterns: -0.0 and NaNs kept
    const bool scanAngleChanged = p.scanAngle != last.scanAngle;
    const unsigned lastN = last.numberOfReturns, lastR = last.returnNumber;
    const unsigned n = p.numberOfReturns, r = p.returnNumber;
    std::uint32_t changed = (channel != current_ ? 64u : 0u) | (pointSourceChanged ? 32u : 0u) | (gpsChanged ? 16u : 0u) |
                            (scanAngleChanged ? 8u : 0u) | (n != lastN ? 4u : 0u);
    if (r != lastR) changed |= r == ((lastR + 1) & 15) ? 1u : r == ((lastR + 15) & 15) ? 2u : 3u;
    xy.EncodeSymbol(c->changedValues[lpr], changed);
    if (changed & 64) {
        xy.EncodeSymbol(c->scannerChannel, (channel - current_ + 4 - 1) & 3);
        Channel* next = used_[channel] ? channels_[channel].get() : &StartChannel(channel, c->last);
        current_ = channel;
        c = next;
    }
    Point14Record& q = c->last;  // the channel's last point, about to become p
    if (changed & 4) xy.EncodeSymbol(c->numberOfReturns[lastN], n);
    if ((changed & 3) == 3) {
        if (gpsChanged) xy.EncodeSymbol(c->returnNumber[lastR], r);
        else xy.EncodeSymbol(c->returnNumberGpsSame, (r - lastR + 16 - 2) & 15);
    }
    const unsigned m = (unsigned(kReturnMap[n][r]) << 1) | unsigned(gpsChanged);
    const unsigned cpr = ReturnPosition(n, r);

    const auto dx = std::int32_t(std::uint32_t(p.x) - std::uint32_t(q.x));
    c->dx.Compress(xy, c->xMedian[m].Get(), dx, n == 1);
    c->xMedian[m].Add(dx);
    const auto dy = std::int32_t(std::uint32_t(p.y) - std::uint32_t(q.y));
    c->dy.Compress(xy, c->yMedian[m].Get(), dy, YContext(n, c->dx.K()));
    c->yMedian[m].Add(dy);

    const unsigned l = ReturnLevel(n, r);
    c->z.Compress(*enc_[kZ], c->lastZ[l], p.z, ZContext(n, (c->dx.K() + c->dy.K()) / 2));
    c->lastZ[l] = p.z;

    changed_[kClassification] |= p.classification != q.classification;
    const unsigned ccc = ((q.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
    enc_[kClassification]->EncodeSymbol(c->classification[ccc], p.classification);

    changed_[kFlags] |= p.Flags() != q.Flags();
    enc_[kFlags]->EncodeSymbol(c->flags[q.Flags()], p.Flags());

    changed_[kIntensity] |= p.intensity != q.intensity;
    const unsigned k = (cpr << 1) | unsigned(gpsChanged);
    c->intensity.Compress(*enc_[kIntensity], c->lastIntensity[k], p.intensity, cpr);
    c->lastIntensity[k] = p.intensity;

    if (scanAngleChanged) {
        changed_[kScanAngle] = true;
        c->scanAngle.Compress(*enc_[kScanAngle], q.scanAngle, p.scanAngle, gpsChanged);
    }
    changed_[kUserData] |= p.userData != q.userData;
    enc_[kUserData]->EncodeSymbol(c->userData[q.userData / 4u], p.userData);
    if (pointSourceChanged) {
        changed_[kPointSource] = true;
        c->pointSourceId.Compress(*enc_[kPointSource], q.pointSourceId, p.pointSourceId, 0);
    }
    if (gpsChanged) {
        changed_[kGpsTime] = true;
        c->gpsTime.Encode(*enc_[kGpsTime], p.gpsTime);
    }
    q = p;
    q.gpsTimeChanged = gpsChanged;
}

void Point14V3::FinishEncode(std::span<std::vector<std::uint8_t>> layers) {
    for (std::size_t i = 0; i < kLayers; ++i) {
        layers[i].clear();
        if (!changed_[i]) continue;  // the decoder copies the field from the first point
        enc_[i]->Done();
        layers[i].swap(out_[i]);
    }
}

}  // namespace lucent::io::laz
