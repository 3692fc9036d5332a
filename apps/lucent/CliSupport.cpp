#include "CliSupport.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <unistd.h>

#include <fmt/core.h>

#include "Ranks.h"
#include "lucent/pipelines/MemoryBudget.h"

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

namespace {

std::string MinutesSeconds(double seconds) {
    const long s = std::lround(std::max(seconds, 0.0));
    return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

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
        // Time left at the stage's pace so far, once there is a pace to go by; the time
        // taken when it ends.
        const double elapsed = std::chrono::duration<double>(now - state->start).count();
        const double f = std::clamp(fraction, 0.0, 1.0);
        std::string time;
        if (finished) time = fmt::format(" in {}", MinutesSeconds(elapsed));
        else if (f > 0.02) time = fmt::format(" ETA {}", MinutesSeconds(elapsed * (1 - f) / f));
        fmt::print(stderr, "\r{:<28.28} [{:=<{}}{:<{}}] {:5.1f}%{:<12}", stage, "", filled, "", width - filled, 100.0 * f,
                   time);
        state->drawn = true;
        if (finished) {
            fmt::print(stderr, "\n");
            state->drawn = false;
            state->stage.clear();
        }
        std::fflush(stderr);
    };
}

Result<std::uint64_t> MemoryBudget(const std::string& text, int sharers) {
    if (text.empty()) return pipelines::AvailableMemoryBytes() / std::uint64_t(std::max(sharers, 1));
    auto given = pipelines::ParseMemorySize(text);
    if (!given) return Fail("--" + given.error());
    return *given;
}

std::filesystem::path TemporaryFolder(const std::filesystem::path& temp, const std::filesystem::path& output) {
    if (!temp.empty()) return temp;
    const std::filesystem::path folder = output.parent_path();
    return folder.empty() ? std::filesystem::path(".") : folder;
}

}  // namespace lucent::cli
