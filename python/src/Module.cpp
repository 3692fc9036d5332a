// The `lucent._lucent` extension module; the package `lucent` (python/lucent/) re-exports it.
#include <pybind11/pybind11.h>

#include "Functions.h"
#include "Jobs.h"
#include "PyCloud.h"
#include "lucent/Version.h"

PYBIND11_MODULE(_lucent, m) {
    m.doc() = "Lucent: transparent, depth-correct rendering of scanned point clouds (SPBR)";
    m.attr("__version__") = LUCENT_VERSION_STRING;
    lucent::python::AddWarningClass(m);
    lucent::python::AddPointCloudClass(m);
    lucent::python::AddFunctions(m);
}
