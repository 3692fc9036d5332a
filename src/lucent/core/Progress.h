#pragma once
// Long operations report progress through a callback; the library never prints.
// The CLI turns it into a bar on stderr. May be called from several threads at once
// only when the operation says so; Lucent's own loops call it from one thread.
// Stable API: ProgressFn.
#include <functional>
#include <string_view>

namespace lucent {

// stage: what is being done ("reading scan.ply"); fraction in [0, 1].
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

inline void ReportProgress(const ProgressFn& progress, std::string_view stage, double fraction) {
    if (progress) progress(stage, fraction);
}

}  // namespace lucent
