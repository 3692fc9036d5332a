#pragma once
// LUCENT_CHECK guards invariants of the code (not of the input) in every build;
// LUCENT_DCHECK is for hot loops and compiles away in release builds.
#include <cstdio>
#include <cstdlib>

#define LUCENT_CHECK(cond)                                                          \
    do {                                                                            \
        if (!(cond)) {                                                              \
            std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            std::abort();                                                           \
        }                                                                           \
    } while (0)

#ifdef NDEBUG
#define LUCENT_DCHECK(cond) \
    do {                    \
    } while (0)
#else
#define LUCENT_DCHECK(cond) LUCENT_CHECK(cond)
#endif
