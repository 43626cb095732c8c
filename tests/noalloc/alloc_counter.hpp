#pragma once
// Counts calls to the global operator new (replaced in alloc_counter.cpp),
// which catches std::vector, std::function and every other C++ allocation.
#include <atomic>
#include <cstddef>

namespace sloop_test {
std::size_t allocations();
}
