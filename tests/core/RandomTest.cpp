#include "lucent/core/Random.h"

#include <array>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace lucent {
namespace {

// The statistical checks draw N values; each tolerance is five standard errors of the
// statistic for that N (stated per check), so a correct generator fails none of them
// for any reasonable seed, while a wrong range, scale or shape fails them all.
constexpr int N = 100'000;

struct Moments {
    double mean = 0, variance = 0;
};
template <class Draw>
Moments MomentsOf(Draw draw) {
    double sum = 0, sum2 = 0;
    for (int i = 0; i < N; ++i) {
        const double v = draw();
        sum += v, sum2 += v * v;
    }
    const double mean = sum / N;
    return {mean, sum2 / N - mean * mean};
}

TEST(Rng, IsTheHashIndexStreamOfItsSeed) {
    Rng rng(5, 3);
    for (std::uint64_t i = 0; i < 10; ++i) EXPECT_EQ(rng.NextU64(), HashIndex(5, i, 3));
}

TEST(Rng, SameSeedGivesTheSameDrawsAndOtherSeedsOrStreamsDiffer) {
    Rng a(42), b(42), c(43), d(42, 1);
    int sameAsOtherSeed = 0, sameAsOtherStream = 0;
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t va = a.NextU64();
        EXPECT_EQ(va, b.NextU64());
        sameAsOtherSeed += va == c.NextU64();
        sameAsOtherStream += va == d.NextU64();
    }
    EXPECT_EQ(sameAsOtherSeed, 0);
    EXPECT_EQ(sameAsOtherStream, 0);
    EXPECT_EQ(Rng(42).Uniform(0.f, 1.f), Rng(42).Uniform(0.f, 1.f));
    EXPECT_EQ(Rng(42).Gauss(), Rng(42).Gauss());
}

TEST(Rng, UnitValuesStayBelowOne) {
    EXPECT_EQ(UnitFloat(0), 0.f);
    EXPECT_LT(UnitFloat(~0ull), 1.f);
    EXPECT_EQ(UnitDouble(0), 0.0);
    EXPECT_LT(UnitDouble(~0ull), 1.0);
}

TEST(Rng, UniformFloatHasTheMeanAndVarianceOfItsInterval) {
    Rng rng(1);
    float lo = 1e9f, hi = -1e9f;
    const Moments m = MomentsOf([&] {
        const float v = rng.Uniform(-2.f, 3.f);
        lo = std::fmin(lo, v), hi = std::fmax(hi, v);
        return double(v);
    });
    // Width 5: variance 25/12; standard errors sqrt(25/12 / N) = 0.0046 for the mean and
    // sqrt(625 (1/80 - 1/144) / N) = 0.0059 for the variance.
    EXPECT_NEAR(m.mean, 0.5, 0.023);
    EXPECT_NEAR(m.variance, 25.0 / 12, 0.03);
    EXPECT_GE(lo, -2.f);
    EXPECT_LE(hi, 3.f);
    EXPECT_LT(lo, -1.99f);
    EXPECT_GT(hi, 2.99f);
}

TEST(Rng, UniformDoubleHasTheMeanAndVarianceOfItsInterval) {
    Rng rng(2);
    const Moments m = MomentsOf([&] { return rng.Uniform(10.0, 11.0); });
    // Width 1: standard errors 0.00091 (mean) and 0.00024 (variance).
    EXPECT_NEAR(m.mean, 10.5, 0.0046);
    EXPECT_NEAR(m.variance, 1.0 / 12, 0.0012);
}

TEST(Rng, GaussIsAStandardNormal) {
    Rng rng(3);
    int withinOneSigma = 0;
    const Moments m = MomentsOf([&] {
        const double v = rng.Gauss();
        withinOneSigma += std::abs(v) < 1;
        return v;
    });
    // Standard errors 0.0032 (mean), sqrt(2 / N) = 0.0045 (variance) and
    // sqrt(0.6827 * 0.3173 / N) = 0.0015 (the fraction within one sigma, which checks the shape).
    EXPECT_NEAR(m.mean, 0, 0.016);
    EXPECT_NEAR(m.variance, 1, 0.023);
    EXPECT_NEAR(double(withinOneSigma) / N, 0.6827, 0.0074);
}

TEST(Rng, BelowCoversZeroToNMinusOneEvenlyAndNeverReachesN) {
    Rng rng(4);
    std::array<int, 7> counts{};
    for (int i = 0; i < N; ++i) {
        const std::uint32_t v = rng.Below(7);
        ASSERT_LT(v, 7u);
        ++counts[v];
    }
    // Each count: N/7 = 14286, standard error sqrt(N (1/7)(6/7)) = 111.
    for (const int c : counts) EXPECT_NEAR(c, N / 7.0, 555);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.Below(1), 0u);
    // The largest bits give n - 1, not n.
    for (const std::uint32_t n : {1u, 2u, 7u, 1000u, 0xFFFFFFFFu}) EXPECT_EQ(UniformBelow(~0ull, n), n - 1);
}

TEST(Rng, BernoulliIsTrueWithItsProbability) {
    Rng rng(5);
    int trues = 0;
    for (int i = 0; i < N; ++i) trues += rng.Bernoulli(0.3);
    // Standard error sqrt(0.3 * 0.7 / N) = 0.0014.
    EXPECT_NEAR(double(trues) / N, 0.3, 0.0072);
    for (int i = 0; i < 100; ++i) {
        EXPECT_FALSE(rng.Bernoulli(0));
        EXPECT_TRUE(rng.Bernoulli(1));
    }
}

}  // namespace
}  // namespace lucent
