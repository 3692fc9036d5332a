#pragma once
// Counter-based randomness: a value is a pure function of (seed, index, stream), so
// results do not depend on how work is split between threads or in which order it runs.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace lucent {

// SplitMix64's finaliser: a bijective mix of 64 bits with good avalanche.
constexpr std::uint64_t Mix64(std::uint64_t v) {
    v ^= v >> 30;
    v *= 0xBF58476D1CE4E5B9ull;
    v ^= v >> 27;
    v *= 0x94D049BB133111EBull;
    v ^= v >> 31;
    return v;
}

// HashIndex in two halves, for loops over many indices of one stream: the stream's key
// once, then one mix per index.
constexpr std::uint64_t StreamKey(std::uint64_t seed, std::uint64_t stream) {
    return Mix64(seed ^ (stream * 0xD6E8FEB86659FD93ull));
}
constexpr std::uint64_t HashWithKey(std::uint64_t key, std::uint64_t index) {
    return Mix64(key + index * 0x9E3779B97F4A7C15ull);
}

// A random 64-bit value for element `index` of stream `stream` under `seed`.
constexpr std::uint64_t HashIndex(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0) {
    return HashWithKey(StreamKey(seed, stream), index);
}

// Uniform in [0, 1) from the top 24 bits (exact in float).
constexpr float UnitFloat(std::uint64_t bits) { return float(bits >> 40) * (1.0f / 16777216.0f); }

// Uniform integer in [0, n) without modulo bias worth noticing for n << 2^32.
constexpr std::uint32_t UniformBelow(std::uint64_t bits, std::uint32_t n) {
    return std::uint32_t(((bits >> 32) * std::uint64_t(n)) >> 32);
}

// Uniform in [0, 1) from the top 53 bits (exact in double).
constexpr double UnitDouble(std::uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

// A small seeded sequential generator for tests and benchmarks: element 0, 1, 2, ... of
// one HashIndex stream. Unlike the std:: distributions (whose algorithms each standard
// library chooses), every draw below is the same under every compiler and library.
struct Rng {
    std::uint64_t key;
    std::uint64_t counter = 0;

    explicit constexpr Rng(std::uint64_t seed, std::uint64_t stream = 0) : key(StreamKey(seed, stream)) {}

    constexpr std::uint64_t NextU64() { return HashWithKey(key, counter++); }
    // lo + (hi - lo) u, u uniform in [0, 1): 24 random bits for float, 53 for double.
    // As with std::uniform_real_distribution, rounding can give hi itself (rarely).
    constexpr float Uniform(float lo, float hi) { return lo + (hi - lo) * UnitFloat(NextU64()); }
    constexpr double Uniform(double lo, double hi) { return lo + (hi - lo) * UnitDouble(NextU64()); }
    // Standard normal by Box-Muller (the cosine half; two draws per value).
    double Gauss() {
        const double u1 = 1.0 - UnitDouble(NextU64());  // (0, 1]: log is finite
        const double u2 = UnitDouble(NextU64());
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    // Uniform integer in [0, n), never n; bias below n / 2^32 (see UniformBelow).
    constexpr std::uint32_t Below(std::uint32_t n) { return UniformBelow(NextU64(), n); }
    // True with probability p.
    constexpr bool Bernoulli(double p) { return UnitDouble(NextU64()) < p; }
};

}  // namespace lucent
