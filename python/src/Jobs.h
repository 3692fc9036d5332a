#pragma once
// Running a library job from Python: the GIL released while it works, Ctrl+C turned into
// the job's cancel token (and then KeyboardInterrupt), warnings into Python warnings,
// library errors into ValueError.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "lucent/core/Cancel.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::python {

class Job {
public:
    // progress: None, or a callable(stage: str, fraction: float), called with the GIL.
    explicit Job(pybind11::object progress = pybind11::none());

    // The controls to hand the library: warnings collected, progress checking for signals.
    const pipelines::JobControl& Control() const { return control_; }

    // Runs `work` without the GIL, then (with it) issues the warnings and raises
    // KeyboardInterrupt, the progress callback's exception, or ValueError(error).
    template <class T> T Run(const std::function<Result<T>()>& work) {
        std::optional<Result<T>> result;
        {
            pybind11::gil_scoped_release release;
            result.emplace(work());
        }
        Finish(*result ? std::string() : result->error(), !*result);
        return std::move(**result);
    }
    void RunVoid(const std::function<Result<void>()>& work);

private:
    void Poll(std::string_view stage, double fraction);
    void Finish(const std::string& error, bool failed);

    pybind11::object progress_;
    CancelToken cancel_;
    pipelines::JobControl control_;
    std::vector<std::string> warnings_;
    bool interrupted_ = false;
    std::unique_ptr<pybind11::error_already_set> callbackError_;  // the progress callback raised
    long long lastPollNs_ = 0;
};

// Issues `text` as a lucent.LucentWarning (the GIL held).
void IssueWarning(const std::string& text);

// Registers LucentWarning on the module (once, before IssueWarning is used).
void AddWarningClass(pybind11::module_& m);

}  // namespace lucent::python
