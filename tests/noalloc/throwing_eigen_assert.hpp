#pragma once
// Included before Eigen in the no-allocation tests: an Eigen assertion,
// including "heap allocation is forbidden", throws so a test can observe it.
#include <stdexcept>
#define eigen_assert(x)                                                          \
    do {                                                                         \
        if (!static_cast<bool>(x)) throw std::logic_error("eigen_assert: " #x); \
    } while (false)
