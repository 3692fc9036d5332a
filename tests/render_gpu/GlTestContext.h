#pragma once
// A headless GL context for a test, or a skip (a failure when CI=true: CI has llvmpipe,
// so a missing context there is a broken setup, not a machine without a GPU).
#include <cstdlib>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "lucent/render_gpu/HeadlessContext.h"

namespace lucent::render_gpu::testing {

inline bool InCi() {
    const char* ci = std::getenv("CI");
    return ci && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

}  // namespace lucent::render_gpu::testing

// Declares `name` (a std::unique_ptr<HeadlessContext>) or skips / fails the test.
#define LUCENT_GL_CONTEXT_OR_SKIP(name)                                                        \
    std::unique_ptr<::lucent::render_gpu::HeadlessContext> name;                               \
    {                                                                                          \
        auto created = ::lucent::render_gpu::HeadlessContext::Create();                        \
        if (!created) {                                                                        \
            if (::lucent::render_gpu::testing::InCi()) FAIL() << "CI=true: " << created.error(); \
            GTEST_SKIP() << "no GL context: " << created.error();                              \
        }                                                                                      \
        name = std::move(*created);                                                            \
    }
