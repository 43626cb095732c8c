#pragma once
// The paper's Table 1 plant as an N-state model (N > 2 adds fast, decoupled
// sensor poles), shared by the compile-cost programs so that each one differs
// only in the capability it exercises.
#include <sloop/blocks/state_space.hpp>

template <int N>
sloop::state_space<double, N, 1, 1> plant() {
    sloop::state_space<double, N, 1, 1> p;
    p.A.setZero();
    p.B.setZero();
    p.C.setZero();
    p.D.setZero();
    p.A(0, 1) = 1;
    p.A(1, 0) = -1.9512e7;
    p.A(1, 1) = -57018;
    p.B(0) = 0.00591;
    p.B(1) = -333.55;
    p.C(0) = 1;
    for (int i = 2; i < N; ++i) {
        p.A(i, i) = -1e6 * i;
        p.A(i, i - 1) = 1e6 * i;
    }
    return p;
}
