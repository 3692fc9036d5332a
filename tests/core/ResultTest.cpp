#include "lucent/core/Result.h"

#include <gtest/gtest.h>

namespace lucent {
namespace {

Result<int> Half(int v) {
    if (v % 2) return Fail("odd: " + std::to_string(v));
    return v / 2;
}

Result<int> Quarter(int v) {
    auto h = Half(v);
    LUCENT_TRY(h);
    return Half(*h);
}

TEST(Result, CarriesValueOrMessage) {
    EXPECT_EQ(*Half(8), 4);
    auto r = Half(3);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "odd: 3");
}

TEST(Result, TryPropagatesTheFirstFailure) {
    EXPECT_EQ(*Quarter(8), 2);
    EXPECT_EQ(Quarter(6).error(), "odd: 3");
    EXPECT_EQ(Quarter(5).error(), "odd: 5");
}

}  // namespace
}  // namespace lucent
