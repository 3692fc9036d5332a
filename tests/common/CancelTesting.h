#pragma once
// For the cancellation tests: timing a call, and running one while a second thread
// cancels its token after a delay.
#include <chrono>
#include <thread>

#include "lucent/core/Cancel.h"

namespace lucent::cancel_testing {

template <class F>
double SecondsOf(F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Calls job(token) with a token that a second thread cancels `delay` after the start;
// returns the seconds the call took.
template <class Job>
double SecondsCancelledAfter(std::chrono::milliseconds delay, Job&& job) {
    CancelToken token;
    std::thread canceller([&] {
        std::this_thread::sleep_for(delay);
        token.Cancel();
    });
    const double seconds = SecondsOf([&] { job(&token); });
    canceller.join();
    return seconds;
}

// A token cancelled already.
inline const CancelToken* CancelledToken() {
    static CancelToken token;
    token.Cancel();
    return &token;
}

}  // namespace lucent::cancel_testing
