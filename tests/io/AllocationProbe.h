#pragma once
// Records the largest single heap allocation (this test binary replaces the global
// operator new), so tests can show that a lying header reserves nothing big.
#include <cstddef>

namespace lucent::io::test {

void ResetLargestAllocation();
std::size_t LargestAllocation();

}  // namespace lucent::io::test
