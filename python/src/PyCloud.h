#pragma once
// lucent.PointCloud: a cloud held for Python, with numpy views of its columns.
#include <memory>
#include <optional>

#include <pybind11/pybind11.h>

#include "lucent/core/PointCloud.h"
#include "lucent/io/SpbrReader.h"

namespace lucent::python {

struct PyCloud {
    std::shared_ptr<PointCloud> cloud = std::make_shared<PointCloud>();
    // An SPBR file's header settings: the defaults of the render options not given.
    std::optional<io::SpbrSettings> spbr;
};

void AddPointCloudClass(pybind11::module_& m);

}  // namespace lucent::python
