#pragma once
// The index's large arrays use the core allocator (see core/LargeVector.h).
#include "lucent/core/LargeVector.h"

namespace lucent::index {

using lucent::HugePageAllocator;
using lucent::LargeVector;

}  // namespace lucent::index
