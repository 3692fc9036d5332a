#pragma once
#include <pybind11/pybind11.h>

namespace lucent::python {

// Registers read, write, normals, planes, render, prepare, save_png and Prepared.
void AddFunctions(pybind11::module_& m);

}  // namespace lucent::python
