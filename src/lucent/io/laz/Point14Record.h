#pragma once
// The 30 bytes of a LAS 1.4 point (formats 6-10) unpacked into the fields the POINT14
// item codes: x, y, z (i32), intensity (u16), byte 14 = return number (low nibble) and
// number of returns (high nibble), byte 15 = classification flags (bits 0-3), scanner
// channel (4-5), scan direction (6), edge of flight line (7), classification, user
// data, scan angle (i16), point source id (u16), GPS time (f64, kept as its bits).
#include <cstdint>
#include <cstring>

namespace lucent::io::laz {

struct Point14Record {
    std::int32_t x = 0, y = 0, z = 0;
    std::uint16_t intensity = 0;
    std::uint8_t returnNumber = 0, numberOfReturns = 0;
    std::uint8_t classificationFlags = 0, channel = 0, scanDirection = 0, edgeOfFlightLine = 0;
    std::uint8_t classification = 0, userData = 0;
    std::int16_t scanAngle = 0;
    std::uint16_t pointSourceId = 0;
    std::uint64_t gpsTime = 0;  // the double's bit pattern: compared and coded as an integer
    bool gpsTimeChanged = false;  // coder state: whether this point's time differed from the last

    static constexpr std::size_t kSize = 30;
    static constexpr std::size_t kFlagsByte = 15;  // where a record's scanner channel lives

    static Point14Record Load(const std::uint8_t* r) {
        Point14Record p;
        std::memcpy(&p.x, r, 4);
        std::memcpy(&p.y, r + 4, 4);
        std::memcpy(&p.z, r + 8, 4);
        std::memcpy(&p.intensity, r + 12, 2);
        p.returnNumber = r[14] & 15;
        p.numberOfReturns = r[14] >> 4;
        p.classificationFlags = r[15] & 15;
        p.channel = (r[15] >> 4) & 3;
        p.scanDirection = (r[15] >> 6) & 1;
        p.edgeOfFlightLine = r[15] >> 7;
        p.classification = r[16];
        p.userData = r[17];
        std::memcpy(&p.scanAngle, r + 18, 2);
        std::memcpy(&p.pointSourceId, r + 20, 2);
        std::memcpy(&p.gpsTime, r + 22, 8);
        return p;
    }

    void Store(std::uint8_t* r) const {
        std::memcpy(r, &x, 4);
        std::memcpy(r + 4, &y, 4);
        std::memcpy(r + 8, &z, 4);
        std::memcpy(r + 12, &intensity, 2);
        r[14] = std::uint8_t(returnNumber | (numberOfReturns << 4));
        r[15] = std::uint8_t(classificationFlags | (channel << 4) | (scanDirection << 6) | (edgeOfFlightLine << 7));
        r[16] = classification;
        r[17] = userData;
        std::memcpy(r + 18, &scanAngle, 2);
        std::memcpy(r + 20, &pointSourceId, 2);
        std::memcpy(r + 22, &gpsTime, 8);
    }

    // Edge of flight line, scan direction and classification flags: the flags layer's value.
    std::uint32_t Flags() const { return std::uint32_t(edgeOfFlightLine << 5 | scanDirection << 4 | classificationFlags); }
    void SetFlags(std::uint32_t f) {
        edgeOfFlightLine = std::uint8_t((f >> 5) & 1);
        scanDirection = std::uint8_t((f >> 4) & 1);
        classificationFlags = std::uint8_t(f & 15);
    }
};

// The scanner channel (0-3) of a POINT14 record: the context every layered item codes in.
inline unsigned ChannelOf(const std::uint8_t* record) { return (record[Point14Record::kFlagsByte] >> 4) & 3; }

}  // namespace lucent::io::laz
