#include "CliSupport.h"
#include "Ranks.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <unistd.h>

#include <fmt/core.h>

namespace lucent::cli {

// Under mpirun only rank 0 prints: every rank meets the same warnings (they prepare the
// same cloud), and errors are agreed on first (Ranks.h: Agree), so each is said once.
int ReportError(std::string_view message) {
    if (ThisProcess().Root()) fmt::print(stderr, "lucent: {}\n", message);
    return 1;
}

void Warn(std::string_view message) {
    if (ThisProcess().Root()) fmt::print(stderr, "lucent: warning: {}\n", message);
}
void Note(std::string_view message) {
    if (ThisProcess().Root()) fmt::print(stderr, "lucent: {}\n", message);
}

ProgressFn TerminalProgress(bool quiet) {
    if (quiet || !ThisProcess().Root() || !isatty(STDERR_FILENO)) return {};
    struct State {
        std::mutex mutex;
        std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
        std::chrono::steady_clock::time_point lastDraw{};
        std::string stage;
        bool drawn = false;
    };
    auto state = std::make_shared<State>();
    return [state](std::string_view stage, double fraction) {
        std::lock_guard lock(state->mutex);
        const auto now = std::chrono::steady_clock::now();
        if (stage != state->stage) {
            if (state->drawn) fmt::print(stderr, "\n");
            state->stage = stage;
            state->start = now;
            state->drawn = false;
        }
        const bool finished = fraction >= 1.0;
        if (now - state->start < std::chrono::seconds(1)) return;  // quick: stay silent
        if (!finished && now - state->lastDraw < std::chrono::milliseconds(100)) return;
        state->lastDraw = now;
        const int width = 30;
        const int filled = int(std::clamp(fraction, 0.0, 1.0) * width);
        fmt::print(stderr, "\r{:<28.28} [{:=<{}}{:<{}}] {:5.1f}%", stage, "", filled, "", width - filled,
                   100.0 * std::clamp(fraction, 0.0, 1.0));
        state->drawn = true;
        if (finished) {
            fmt::print(stderr, "\n");
            state->drawn = false;
            state->stage.clear();
        }
        std::fflush(stderr);
    };
}

}  // namespace lucent::cli
