#pragma once
// sloop: forwarding header
// estimate_bd_x0 is now fit_input_matrices (the verb of every fit is fit_):
// this header moved to <sloop/ident/fit_input_matrices.hpp> and forwards there
// for one release (README, changelog).
#include <sloop/ident/fit_input_matrices.hpp>
