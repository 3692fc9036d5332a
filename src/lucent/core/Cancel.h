#pragma once
// A request to stop a long job (normals, density, buffer build, render) from another
// thread: the viewer's "cancel", Ctrl+C in a Python session. Jobs poll it between
// blocks of work (never per point), finish the OpenMP region they are in without
// throwing, and report "cancelled"; what they return then is not to be used.
// Stable API: CancelToken.
#include <atomic>

namespace lucent {

class CancelToken {
public:
    void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }
    void Reset() { cancelled_.store(false, std::memory_order_relaxed); }
    bool Cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> cancelled_{false};
};

// Null means "cannot be cancelled".
inline bool IsCancelled(const CancelToken* token) { return token && token->Cancelled(); }

}  // namespace lucent
