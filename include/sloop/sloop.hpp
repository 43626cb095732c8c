#pragma once
// Everything sloop offers, in one include.

#include <sloop/core/types.hpp>
#include <sloop/core/concepts.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/sim/expm.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/sim/horizon.hpp>
#include <sloop/sim/stepper.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/sim/run.hpp>
#include <sloop/sim/simulate.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/io/csv.hpp>
#include <sloop/io/trace_csv.hpp>
