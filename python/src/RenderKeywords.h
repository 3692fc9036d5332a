#pragma once
// The keyword arguments of lucent.render / prepare: the CLI's option names with
// underscores for hyphens (look_at for --look-at, point_size for --point-size), plus
// width and height for --size. Values are given as Python values (numbers, tuples,
// None) or as the CLI's text ("1,2,3", "walls", "#ffffff"), turned into the text the
// library's option parser reads (pipelines/RenderOptions.h), so both front ends parse
// one way. Python floats are written with repr(), which reads back to the same double.
#include <set>
#include <string>

#include <pybind11/pybind11.h>

#include "lucent/io/SpbrReader.h"
#include "lucent/pipelines/RenderOptions.h"

namespace lucent::python {

struct RenderKeywords {
    pipelines::RenderOptionText text;
    std::set<std::string> given;  // RenderRequest field names given (for an SPBR file's defaults)
};

// Fails with TypeError on an unknown keyword or a value of the wrong kind, naming it.
RenderKeywords ParseRenderKeywords(const pybind11::dict& keywords);

// The request, applying an SPBR file's header settings to the fields not given;
// ValueError naming the keyword when an option is out of range.
pipelines::RenderRequest ToRequest(const RenderKeywords& keywords, const io::SpbrSettings* spbr);

// The names ParseRenderKeywords takes, for the docstrings.
std::string RenderKeywordList();

}  // namespace lucent::python
