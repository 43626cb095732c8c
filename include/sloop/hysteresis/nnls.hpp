#pragma once
// sloop: forwarding header
// nnls moved to optim/nnls.hpp (a solver, not a hysteresis model); this
// path forwards to it for one release (README, changelog).
#include <sloop/optim/nnls.hpp>
