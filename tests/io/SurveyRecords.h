#pragma once
// Synthesised LAS point records of an airborne survey, for the LAZ tests: several scanner
// channels interleaved (formats 6-8), multiple returns sharing a GPS time, rare jumps in
// time (new time sequences) and position (another flight line), colour changing slowly,
// NIR, and `extra` extra bytes of which the even ones never change (so their layers are
// empty). Formats 0-3 take the same fields in their legacy layout. `channels` false keeps
// every point on scanner channel 0.
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "lucent/io/LasFormat.h"
#include "lucent/io/laz/Point14Record.h"

namespace lucent::io::test {

inline std::size_t SurveyRecordLength(int format, std::size_t extra) { return LasLayout::For(format).size + extra; }

inline std::vector<std::uint8_t> SurveyRecords(int format, std::size_t extra, std::size_t count, unsigned seed,
                                               bool channels = true) {
    const LasLayout layout = LasLayout::For(format);
    const std::size_t length = layout.size + extra;
    std::vector<std::uint8_t> records(count * length);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> small(-40, 40);
    double time = 400000.0;
    std::int32_t x = 1000000, y = -2000000, z = 5000;
    std::uint16_t r = 30000, g = 20000, b = 10000, nir = 500;
    unsigned channel = 0, returns = 1, ret = 1;
    const unsigned maxReturns = layout.extended ? 9 : 5;
    for (std::size_t i = 0; i < count; ++i) {
        if (ret > returns) {
            returns = 1 + unsigned(rng() % maxReturns);
            ret = 1;
            time += (rng() % 50 == 0) ? 1e6 : 1e-5 * double(1 + rng() % 3);
            if (rng() % 7 == 0 && channels) channel = rng() % 4;
        }
        x += small(rng), y += small(rng), z += small(rng) / 4;
        if (rng() % 1000 == 0) x += 5000000;
        std::uint8_t* rec = records.data() + i * length;
        const auto intensity = std::uint16_t(1000 + rng() % 200);
        const auto classification = std::uint8_t(ret == returns ? 2 : 5);
        const auto userData = std::uint8_t(i / 5000);
        const auto pointSource = std::uint16_t(7 + i / 20000);
        if (layout.extended) {
            laz::Point14Record p;
            p.x = x, p.y = y, p.z = z;
            p.intensity = intensity;
            p.returnNumber = std::uint8_t(ret), p.numberOfReturns = std::uint8_t(returns);
            p.classificationFlags = std::uint8_t(rng() % 64 == 0 ? 1 : 0);
            p.channel = std::uint8_t(channel);
            p.scanDirection = std::uint8_t((i / 300) & 1);
            p.edgeOfFlightLine = std::uint8_t(i % 1000 == 999);
            p.classification = classification;
            p.userData = userData;
            p.scanAngle = std::int16_t(int(i % 3000) - 1500);
            p.pointSourceId = pointSource;
            std::memcpy(&p.gpsTime, &time, 8);
            p.Store(rec);
        } else {
            std::memcpy(rec, &x, 4), std::memcpy(rec + 4, &y, 4), std::memcpy(rec + 8, &z, 4);
            std::memcpy(rec + 12, &intensity, 2);
            rec[14] = std::uint8_t(ret | returns << 3 | ((i / 300) & 1) << 6 | (i % 1000 == 999 ? 0x80 : 0));
            rec[15] = std::uint8_t(classification | (rng() % 64 == 0 ? 0x20 : 0));
            rec[16] = std::uint8_t(std::int8_t(int(i % 180) - 90));
            rec[17] = userData;
            std::memcpy(rec + 18, &pointSource, 2);
            if (layout.gpsTime >= 0) std::memcpy(rec + layout.gpsTime, &time, 8);
        }
        if (layout.rgb >= 0) {
            if (rng() % 3 == 0) r += std::uint16_t(small(rng)), g += std::uint16_t(small(rng)), b += std::uint16_t(small(rng));
            std::memcpy(rec + layout.rgb, &r, 2), std::memcpy(rec + layout.rgb + 2, &g, 2), std::memcpy(rec + layout.rgb + 4, &b, 2);
        }
        if (layout.nir >= 0) {
            nir = std::uint16_t(nir + small(rng));
            std::memcpy(rec + layout.nir, &nir, 2);
        }
        for (std::size_t e = 0; e < extra; ++e) rec[layout.size + e] = e % 2 ? std::uint8_t(i * (e + 1)) : std::uint8_t(e);
        ++ret;
    }
    return records;
}

// A LAS header for `count` records: version 1.2 (227 bytes) for formats 0-5, 1.4 (375
// bytes, 64-bit count) for 6-10; scale 0.001, bounds left zero.
inline std::vector<std::uint8_t> SurveyHeader(int format, std::size_t extra, std::uint64_t count) {
    const bool las14 = format >= 6;
    std::vector<std::uint8_t> h(las14 ? 375 : 227, 0);
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1, h[25] = las14 ? 4 : 2;
    const auto headerSize = std::uint16_t(h.size());
    std::memcpy(h.data() + 94, &headerSize, 2);
    h[104] = std::uint8_t(format);
    const auto length = std::uint16_t(SurveyRecordLength(format, extra));
    std::memcpy(h.data() + 105, &length, 2);
    const auto legacy = std::uint32_t(las14 ? 0 : count);
    std::memcpy(h.data() + 107, &legacy, 4);
    for (int a = 0; a < 3; ++a) {
        const double scale = 0.001;
        std::memcpy(h.data() + 131 + 8 * a, &scale, 8);
    }
    if (las14) std::memcpy(h.data() + 247, &count, 8);
    return h;
}

}  // namespace lucent::io::test
