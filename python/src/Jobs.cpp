#include "Jobs.h"

#include <chrono>

namespace py = pybind11;

namespace lucent::python {
namespace {

// Signals are looked at no more often than this: each look takes the GIL.
constexpr long long kPollIntervalNs = 50'000'000;

long long NowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

PyObject* warningClass = nullptr;

}  // namespace

void AddWarningClass(py::module_& m) {
    warningClass = PyErr_NewExceptionWithDoc("lucent.LucentWarning",
                                             "A note from Lucent on the data or the options (a column dropped, a "
                                             "point size chosen short of its goal, ...).",
                                             PyExc_UserWarning, nullptr);
    m.add_object("LucentWarning", py::handle(warningClass));
}

void IssueWarning(const std::string& text) {
    if (PyErr_WarnEx(warningClass, text.c_str(), 1) != 0) throw py::error_already_set();
}

Job::Job(py::object progress) : progress_(std::move(progress)) {
    control_.warn = [this](std::string_view w) { warnings_.emplace_back(w); };
    control_.progress = [this](std::string_view stage, double fraction) { Poll(stage, fraction); };
    control_.cancel = &cancel_;
}

// Called by the library without the GIL, from the job's thread.
void Job::Poll(std::string_view stage, double fraction) {
    const long long now = NowNs();
    if (now - lastPollNs_ < kPollIntervalNs && fraction < 1.0) return;
    lastPollNs_ = now;
    if (cancel_.Cancelled()) return;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {  // Ctrl+C: the handler raised KeyboardInterrupt
        PyErr_Clear();
        interrupted_ = true;
        cancel_.Cancel();
        return;
    }
    if (progress_.is_none()) return;
    try {
        progress_(py::str(stage.data(), stage.size()), fraction);
    } catch (py::error_already_set& e) {
        callbackError_ = std::make_unique<py::error_already_set>(std::move(e));
        cancel_.Cancel();
    }
}

void Job::Finish(const std::string& error, bool failed) {
    for (const auto& w : warnings_) IssueWarning(w);
    warnings_.clear();
    if (interrupted_) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    }
    if (callbackError_) throw *callbackError_;
    if (failed) throw py::value_error(error);
}

void Job::RunVoid(const std::function<Result<void>()>& work) {
    std::optional<Result<void>> result;
    {
        py::gil_scoped_release release;
        result.emplace(work());
    }
    Finish(*result ? std::string() : result->error(), !*result);
}

}  // namespace lucent::python
