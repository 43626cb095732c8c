#pragma once
// A continuous second-order model in the coordinates of Table 1
// (x = [X, dX/dt]), with the figures the paper's table implies; its own
// header so that the report writer needs no identification code
// (experiment.hpp's describe() fills it).

#include <sloop/blocks/state_space.hpp>

#include <complex>

namespace paper {

struct model_summary {
    std::complex<double> p1, p2;  // slow pole first
    double zero = 0, dc_gain = 0;
    sloop::state_space<double, 2, 1, 1> form;
};

}  // namespace paper
